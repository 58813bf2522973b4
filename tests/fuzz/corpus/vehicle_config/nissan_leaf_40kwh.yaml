# A production EV from public data, to show the model is general: Nissan Leaf ZE1 40 kWh (2018),
# 16-inch wheels. Keys and units: docs/vehicles.md.
name: Nissan Leaf 40 kWh (ZE1, 16-inch wheels)
source: >
  Public manufacturer data as reported by the press: 110 kW / 320 N·m synchronous motor, 40 kWh
  battery (350 V class, 24 modules), c_d 0.28 (Nissan, quoted e.g. by cars.app 2025 on the
  outgoing model), wheelbase 2.70 m, kerb mass ~1580 kg; WLTP combined 19.4 kWh/100 km with 16-inch
  wheels (Nissan Austria, reported by pushevs.com 2018-01-11; plug-to-wheel, i.e. with charging
  losses). ASSUMED: test mass 1650 kg (kerb + driver and load), CG position and height,
  frontal area 2.28 m², reduction ratio 8.19, rated (continuous) power 80 kW, the rolling
  resistance and tire data of the dissertation's tire, and the battery: the dissertation's
  LiFePO4 cell model scaled to the Leaf's pack energy and voltage (110s82p = 352 V, 39.9 kWh;
  the real pack is NMC).
body:
  mass_kg: 1650
  wheelbase_m: 2.70
  cg_to_front_m: 1.13          # ASSUMED: 58 % of the weight on the front axle
  cg_to_rear_m: 1.57
  cg_height_m: 0.55            # ASSUMED
  drag_coefficient: 0.28
  frontal_area_m2: 2.28        # ASSUMED
driveline:
  wheel_radius_m: 0.316        # 205/55 R16
  wheel_inertia_kgm2: 1.2      # ASSUMED
  axle_inertia_front_kgm2: 3.7e-3
  axle_inertia_rear_kgm2: 3.7e-3
  motor_inertia_kgm2: 0.05     # ASSUMED
  gear_ratio: 8.19             # single reduction; ASSUMED value
  differential_ratio: 1.0
  front_wheel_drive: true
powertrain:
  motor_type: synchronous
  rated_power_w: 80000         # ASSUMED continuous rating
  peak_power_w: 110000
  peak_torque_nm: 320
  max_speed_rpm: 10500
  size_factor: 0.99            # ASSUMED (f_norm for a ~100 kW machine, Fig. 2.16 trend)
  gear_efficiency: 0.97
  inverter_efficiency: 0.96    # ASSUMED
  aux_power_w: 300
battery:
  cells_series: 110
  cells_parallel: 82
  modules: 24
  cell_capacity_ah: 1.38
  initial_soc: 0.9
ambient_K: 298.15
