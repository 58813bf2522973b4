study: scenario
scenario: speed-ramp
set:
  control.design_plant.J_W_kgm2: 0.1243
monte_carlo:
  draws: 20
  parameters:
    plant.J_W_kgm2: {distribution: normal, mean: 1.0, std: 0.1, scale: true}
    sensor.T_m_s: {distribution: uniform, from: 0.5e-3, to: 5.0e-3}
