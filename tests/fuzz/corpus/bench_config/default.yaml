# The default VEL bench: one driven side, dissertation ch. 4.2, Table 4.2 (SI units).
# Keys and units: docs/configuration.md.
name: VEL bench, Table 4.2 (J_W = 0.1243)
step_s: 1.0e-4              # loop period: 10 kHz

plant:                      # three-mass model, eq. 4.3
  J_M_kgm2: 0.6             # loading machine
  J_S_kgm2: 0.0243          # CV shaft (J_T = J_M + J_S)
  J_W_kgm2: 0.1243          # wheel hub: reproduces every published pole and gain (spec ch4a §3.3);
                            # Table 4.2 prints 0.464, see config/bench/table_jw0464.yaml
  J_Ax_kgm2: 3.7e-4         # axle
  J_D_kgm2: 0.01            # differential
  J_E_kgm2: 0.03            # vehicle e-motor
  J_g_kgm2: 0.0524          # gearbox
  i_g: 4                    # gearbox ratio
  i_D: 2.5                  # differential ratio
  K_S_nm_per_rad: 171450    # CV-shaft stiffness
  D_S_nms_per_rad: 5.99     # CV-shaft damping
  K_Ax_nm_per_rad: 7700     # axle stiffness
  D_Ax_nms_per_rad: 3.57    # axle damping

drive:                      # eq. 4.5
  alpha_t_rad_s: 1800       # FOC moment bandwidth
  T_d_s: 2.0e-4             # drive dead time

sensor:                     # eq. 4.6
  T_m_s: 7.0e-4             # measurement dead time
  encoder_counts_per_rev: 2097152  # sin/cos encoder, 2048 lines x 1024 interpolation (0 = ideal)

differential:               # eq. 4.1 (optional section; these are the defaults)
  M_F0_nm: 0.5
  k_M: 0.06
  k_dw_nms_per_rad: 0.06
  sign_smoothing_rad_s: 0.05  # sgn smoothed as tanh(dw / 0.05 rad/s), docs/design-notes.md

limits:                     # optional; saturation with anti-windup in every integrator
  machine_moment_nm: 2500   # loading machine nominal moment, Table 4.1
  drive_moment_nm: 2100     # powertrain at the differential output: 210 N·m (Table 2.2) x ig iD

moment_control:             # eq. 4.30, the moment loop of LQI*
  k_FF: 0.2
  k_I_per_s: 8

safety:                     # trips latch a safe state: commands ramp to zero
  max_speed_rad_s: 230      # 2000 rpm machine limit (Table 4.1) + 10 %
  max_tracking_error_rad_s: 25
  max_saturation_s: 0.5
  ramp_nm_per_s: 25000

control:
  gains: design             # design: LQ/LQI from Q, R on this plant; fixed: the gains below
  lq:  {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7], R: 1500}             # eq. 4.18
  lqi: {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7, 1.0e10], R: 1500}     # eq. 4.21
  pi:  {kp: 260, ki: 2050}                                        # 4.3.2.3
  fixed:                    # the published gains, eq. 4.19 and 4.22
    K_LQ: [250.75, -1211.20, 12.07, 612.79, 14.07]
    L_LQ: [401.65, 0.01, 97.35, -0.08, 3.38]
    F_LQ: 277
    K_LQI: [256.1, -1602.7, 13.1, 328.9, 51.3, 2582]
    L_LQI: [410.29, 0.01, 105.91, -0.04, 12.31]
    F_LQI: 320.5
