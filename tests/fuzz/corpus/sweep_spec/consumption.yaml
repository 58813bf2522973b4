# SPDX-License-Identifier: Apache-2.0
# Energy consumption of the shipped vehicles over the WLTC classes and the NEDC against the
# ambient temperature (the battery's and the tires' temperature start there): 2 x 5 x 7 = 70
# points of the street model of ch. 2 (backward mode).
# Run: velbench sweep config/sweeps/consumption.yaml   (docs/sweeps.md)
name: consumption, vehicles x cycles x ambient
study: street
vehicles: [a_class_research_ev, nissan_leaf_40kwh]
cycles: [wltc_class1, wltc_class2, wltc_class3a, wltc_class3b, nedc]
mode: backward
grid:
  ambient_K: {from: 253.15, to: 313.15, steps: 7}   # -20 ... +40 °C
metric: consumption_wh_per_km
