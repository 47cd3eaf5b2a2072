# SPEC.md §6, box size: twice as wide (16.5 mm), with twice the particles
# (15,000 bronze, 45,000 glass) so the bed is as high (about 6.5 mm). At
# 55 Hz, Gamma = 11 (SPEC does not give the shaking). Gas: 50 cells across
# (0.33 mm, as the reference).
extends: air_55Hz_G11.yaml

simulation:
  output: runs/wide_16.5mm_55Hz_G11

components:
  bed:
    region_max: [16.5 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 15000, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 45000, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [16.5 mm, 0.65 mm, 39.6 mm]
  gas:
    hi: [16.5 mm, 0.65 mm, 40.92 mm]
    cells: [50, 1, 128]
