# SPEC.md §6, bed height: about 9.7 mm, 1.5 times the reference: 11,250
# bronze, 33,750 glass in the reference box. Inserted over the lowest 35 mm
# (packing 0.18; the box's top is at 38.7 mm at the start, phase -pi/2). At
# 55 Hz, Gamma = 11.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/bed_9.7mm_55Hz_G11

components:
  bed:
    region_max: [8.25 mm, 0.65 mm, 35 mm]
    groups:
      - {species: bronze, count: 11250, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 33750, radius: 55 um, sigma: 7.5 um, clip: 3}
