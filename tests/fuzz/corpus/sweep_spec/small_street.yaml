study: street
vehicles: [nissan_leaf_40kwh]
cycles: [nedc]
mode: forward
grid:
  ambient_K: {values: [263.15, 298.15]}
