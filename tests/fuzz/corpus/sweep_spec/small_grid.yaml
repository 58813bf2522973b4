study: scenario
scenario: torque-inversion
duration_s: 0.2
controllers: [PI, LQI]
seeds: [1, 2]
grid:
  sensor.T_m_s: {from: 1.0e-3, to: 2.0e-3, steps: 3}
metric: stable
