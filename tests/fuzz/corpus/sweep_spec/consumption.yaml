# SPDX-License-Identifier: Apache-2.0
# Energy consumption of the shipped vehicles over the WLTC classes and the NEDC against the
# ambient temperature (the battery's and the tires' temperature start there): 2 x 5 x 6 = 60
# points of the street model of ch. 2 (backward mode). From -10 °C: the battery model's internal
# resistance is singular below 260.8 K (such a point would be an error row).
# Run: velbench sweep config/sweeps/consumption.yaml   (docs/sweeps.md)
name: consumption, vehicles x cycles x ambient
study: street
vehicles: [a_class_research_ev, nissan_leaf_40kwh]
cycles: [wltc_class1, wltc_class2, wltc_class3a, wltc_class3b, nedc]
mode: backward
grid:
  ambient_K: {from: 263.15, to: 313.15, steps: 6}   # -10 ... +40 °C
metric: consumption_wh_per_km
