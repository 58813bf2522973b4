# The dissertation's vehicle under test (ch. 2, Tables 2.2, 2.3, 2.8): front-driven battery-electric
# Mercedes A-Class research vehicle, 45 kW induction machine, LiFePO4 pack of 19 modules (364.8 V).
# Keys and units: docs/vehicles.md.
name: A-Class research EV (dissertation test vehicle)
source: >
  Dissertation Tables 2.2, 2.3 and 2.8. Not in the text (marked ASSUMED): drag coefficient and
  frontal area. The text does not say which A-Class generation the research vehicle is. Public
  figures: the 2012-2018 A-Class (W176) has c_d from 0.26 and A_F 2.20 m² (Mercedes-Benz data
  quoted by mbpassion.de, 2018-04, and goauto.com.au, 2018-05-01, which gives 0.38 for its
  worst-case variant); the spec quotes 0.31-0.32 and 2.2-2.3 m² for the first generation
  (spec ch2 §15.1). We take c_d 0.31 and A_F 2.26 m² for a converted, less streamlined car.
  Also assumed: air density, inverter efficiency (the map of Fig. 2.17 is not numeric) and the
  brake hardware (ch. 2.1.5 gives no parameters).
body:
  mass_kg: 1528
  wheelbase_m: 2.59
  cg_to_front_m: 1.47
  cg_to_rear_m: 1.11
  cg_height_m: 0.45
  drag_coefficient: 0.31       # ASSUMED
  frontal_area_m2: 2.26        # ASSUMED
  air_density_kg_m3: 1.2       # ASSUMED (ISA at ~20 °C)
driveline:
  wheel_radius_m: 0.31
  wheel_inertia_kgm2: 1.33
  axle_inertia_front_kgm2: 3.7e-3
  axle_inertia_rear_kgm2: 3.7e-3
  motor_inertia_kgm2: 0.03
  gearbox_inertia_kgm2: 0.0524     # Table 4.2: not in eq. 2.5, but the bench's J_Pt2W has it
  differential_inertia_kgm2: 0.01  # Table 4.2
  gear_ratio: 4
  differential_ratio: 2.5
  front_wheel_drive: true
powertrain:
  motor_type: induction
  rated_power_w: 45000
  peak_power_w: 68000
  peak_torque_nm: 210
  max_speed_rpm: 13000
  size_factor: 0.978           # f_norm, Fig. 2.16
  gear_efficiency: 0.97
  inverter_efficiency: 0.95    # ASSUMED constant
  aux_power_w: 300
battery:
  cells_series: 114            # 19 modules x 6s (spec ch2 §11.1)
  cells_parallel: 50
  modules: 19
  cell_capacity_ah: 1.38
  initial_soc: 0.9
ambient_K: 298.15
