# SPEC.md §3 and §6: the 3D box, 4.4 x 4.4 mm ground area, bed about 6.5 mm
# high: 105,600 particles (26,400 bronze, 79,200 glass: the reference's 1:3),
# on a 3D gas grid of 13 x 13 cells across (0.338 mm) and 128 up, as the
# reference in z. At 55 Hz, Gamma = 11. Not run in the tests: 3.5 times the
# reference bed.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/box3d_4.4mm_55Hz_G11

components:
  bed:
    region_max: [4.4 mm, 4.4 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 26400, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 79200, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [4.4 mm, 4.4 mm, 39.6 mm]
  gas:
    dimensions: 3
    hi: [4.4 mm, 4.4 mm, 40.92 mm]
    cells: [13, 13, 128]
