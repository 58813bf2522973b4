step_s: 1.0e-4
plant: {J_M_kgm2: 0.6, J_S_kgm2: 0.0243, J_W_kgm2: 0.1243, J_Ax_kgm2: 3.7e-4, J_D_kgm2: 0.01, J_E_kgm2: 0.03, J_g_kgm2: 0.0524, i_g: 4, i_D: 2.5, K_S_nm_per_rad: 171450, D_S_nms_per_rad: 5.99, K_Ax_nm_per_rad: 7700, D_Ax_nms_per_rad: 3.57}
drive: {alpha_t_rad_s: 1800, T_d_s: 2.0e-4}
sensor: {T_m_s: 7.0e-4}
differential: {M_F0_nm: 0.5, k_M: 0.06, k_dw_nms_per_rad: 0.06, sign_smoothing_rad_s: 0.05}
limits: {machine_moment_nm: 2500, drive_moment_nm: 2100}
moment_control: {k_FF: 0.2, k_I_per_s: 8}
safety: {max_speed_rad_s: 230, max_tracking_error_rad_s: 25, max_saturation_s: 0.5, ramp_nm_per_s: 25000}
control:
  gains: design
  lq: {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7], R: 1500}
  lqi: {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7, 1.0e10], R: 1500}
  pi: {kp: 260, ki: 2050}
