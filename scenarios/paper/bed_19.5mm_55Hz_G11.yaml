# SPEC.md §6, bed height: about 19.5 mm, three times the reference: 22,500
# bronze, 67,500 glass. The box is 79.2 mm high (the bed's top near 20 mm,
# its flight above that), the particles inserted over the lowest 70 mm
# (packing 0.18), the gas grid 248 cells of 0.33 mm from -1.32 to 80.52 mm.
# At 55 Hz, Gamma = 11.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/bed_19.5mm_55Hz_G11

components:
  bed:
    region_max: [8.25 mm, 0.65 mm, 70 mm]
    groups:
      - {species: bronze, count: 22500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 67500, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [8.25 mm, 0.65 mm, 79.2 mm]
  gas:
    hi: [8.25 mm, 0.65 mm, 80.52 mm]
    cells: [25, 1, 248]
