name: minimal
body: {mass_kg: 1528, wheelbase_m: 2.59, cg_to_front_m: 1.47, cg_to_rear_m: 1.11, cg_height_m: 0.45, drag_coefficient: 0.31, frontal_area_m2: 2.26}
driveline: {wheel_radius_m: 0.31, wheel_inertia_kgm2: 1.33, axle_inertia_front_kgm2: 3.7e-3, axle_inertia_rear_kgm2: 3.7e-3, motor_inertia_kgm2: 0.03, gear_ratio: 4, differential_ratio: 2.5}
powertrain: {motor_type: synchronous, rated_power_w: 45000, peak_power_w: 68000, peak_torque_nm: 210, max_speed_rpm: 13000, size_factor: 0.978, gear_efficiency: 0.97, inverter_efficiency: 0.95, aux_power_w: 300}
battery: {cells_series: 114, cells_parallel: 50, modules: 19, cell_capacity_ah: 1.38, initial_soc: 0.9}
