# SPEC.md §6, density ratio: glass at 1000 kg/m^3 instead of 2525 (bronze
# 8900: a ratio of 8.9 instead of 3.5), at 55 Hz, Gamma = 11.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/glass_1000_55Hz_G11

species:
  glass: {density: 1000 kg/m^3}
