name: all sections
body: {mass_kg: 1528, wheelbase_m: 2.59, cg_to_front_m: 1.47, cg_to_rear_m: 1.11, cg_height_m: 0.45, drag_coefficient: 0.31, frontal_area_m2: 2.26}
driveline: {wheel_radius_m: 0.31, wheel_inertia_kgm2: 1.33, axle_inertia_front_kgm2: 3.7e-3, axle_inertia_rear_kgm2: 3.7e-3, motor_inertia_kgm2: 0.03, gear_ratio: 4, differential_ratio: 2.5, front_wheel_drive: false, wheel_inertia_in_lambda: true}
powertrain: {motor_type: induction, rated_power_w: 45000, peak_power_w: 68000, peak_torque_nm: 210, max_speed_rpm: 13000, size_factor: 0.978, gear_efficiency: 0.97, inverter_efficiency: 0.95, aux_power_w: 300, regen_speed_low_m_s: 1.39, regen_speed_high_m_s: 4.72}
battery: {cells_series: 114, cells_parallel: 50, modules: 19, cell_capacity_ah: 1.38, initial_soc: 0.9, n_cycles: 100, current_filter_s: 10}
rolling_resistance: {f_RR: 0.01, v_w0_m_s: 30, k: 1, h0_w_per_m2k: 10, tire_area_m2: 0.5, epsilon_per_K: 0.005, tire_cp_j_per_kgk: 1500, tire_mass_kg: 9}
tire: {B_x: 10, C_x: 1.65, D_x_n: 4000, E_x: 0.1, carcass_stiffness_n_per_m: 1e5, sigma_kappa0_m: 0.3, sigma_min_m: 0.02, v_low_m_s: 1, k_v_low0_ns_per_m: 100, peak_slip_scale: 1}
brake: {max_pressure_pa: 1e7, front_torque_per_pa_nm: 1.2e-4, rear_torque_per_pa_nm: 0.5e-4, pressure_time_constant_s: 0.05}
driver: {kp_per_s: 1, ki_per_s2: 0.1, preview_window_s: 1}
ambient_K: 298.15
