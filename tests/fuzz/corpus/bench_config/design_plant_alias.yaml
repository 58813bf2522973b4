step_s: 1.0e-4
plant: &p {J_M_kgm2: 0.6, J_S_kgm2: 0.0243, J_W_kgm2: 0.1243, J_Ax_kgm2: 3.7e-4, J_D_kgm2: 0.01, J_E_kgm2: 0.03, J_g_kgm2: 0.0524, i_g: 4, i_D: 2.5, K_S_nm_per_rad: 171450, D_S_nms_per_rad: 5.99, K_Ax_nm_per_rad: 7700, D_Ax_nms_per_rad: 3.57}
drive: {alpha_t_rad_s: 1800, T_d_s: 2.0e-4}
sensor: {T_m_s: 7.0e-4}
control:
  design_plant: {J_W_kgm2: 0.464, i_g: 4}
  gains: design
  lq: &w {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7], R: 1500}
  lqi: {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7, 1.0e10], R: 1500}
  pi: {kp: 260, ki: 2050}
