# SPEC.md §6, three species in a higher bed: 7,500 bronze (8900 kg/m^3),
# 7,500 "X" (6000) and 30,000 glass (2525), a bed about 9.5 mm high, at
# 125 Hz, Gamma = 9. Inserted over the lowest 35 mm (packing 0.18; the box's
# top is at 38.7 mm at the start).
extends: air_55Hz_G11.yaml

simulation:
  end_time: 15 s
  output: runs/three_species_9.5mm_125Hz_G9

species:
  X: {density: 6000 kg/m^3}

components:
  box:
    frequency: 125 Hz
    gamma: 9
  bed:
    region_max: [8.25 mm, 0.65 mm, 35 mm]
    groups:
      - {species: bronze, count: 7500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: X, count: 7500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 30000, radius: 55 um, sigma: 7.5 um, clip: 3}
