# SPDX-License-Identifier: Apache-2.0
# The measurement-delay study of ch. 4.3.5 as a grid: torque inversion (S1) for PI, LQ and LQI
# over the measurement dead time T_m and the wheel-hub inertia J_W. The controllers keep their
# design on the nominal plant (control.design_plant), so the grid shows where each loop loses
# stability when the bench is not the model. 3 x 10 x 6 = 180 points.
# Run: velbench sweep config/sweeps/delay_boundary.yaml   (docs/sweeps.md)
name: delay boundary, PI / LQ / LQI
study: scenario
scenario: torque-inversion
bench: bench/default.yaml
controllers: [PI, LQ, LQI]
seed: 1
set:
  control.design_plant.J_W_kgm2: 0.1243     # the controllers' model stays nominal
grid:
  sensor.T_m_s: {from: 0.5e-3, to: 5.0e-3, steps: 10}
  plant.J_W_kgm2: {values: [0.1243, 0.2, 0.3, 0.464, 0.6, 0.8]}
metric: stable
