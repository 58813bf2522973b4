# SPDX-License-Identifier: Apache-2.0
# The parameter-uncertainty study of ch. 4.3.6 at scale: torque inversion (S1) with LQI*, 10,000
# draws of the powertrain-side inertias and the axle stiffness, each an independent factor
# uniform in [0.5, 1.5] on its configured value (the dissertation scales J_Pt2W as a whole: here
# each inertia draws its own factor). The controllers keep the nominal model
# (control.design_plant) and, as in the library's study, the machine limit is lifted so a run
# measures the controller rather than the limit (max_machine_moment_nm shows what it needed).
# Run: velbench sweep config/sweeps/param_uncertainty.yaml   (docs/sweeps.md)
name: parameter uncertainty, 10,000 draws
study: scenario
scenario: torque-inversion
bench: bench/default.yaml
controllers: [LQI*]
seed: 4036
set:
  control.design_plant.J_Ax_kgm2: 3.7e-4
  control.design_plant.J_D_kgm2: 0.01
  control.design_plant.J_E_kgm2: 0.03
  control.design_plant.J_g_kgm2: 0.0524
  control.design_plant.K_Ax_nm_per_rad: 7700
  limits.machine_moment_nm: 1.0e6
  limits.drive_moment_nm: 1.0e6
monte_carlo:
  draws: 10000
  parameters:
    plant.J_Ax_kgm2: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
    plant.J_D_kgm2: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
    plant.J_E_kgm2: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
    plant.J_g_kgm2: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
    plant.K_Ax_nm_per_rad: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
metric: peak_error_after_event_rad_s
