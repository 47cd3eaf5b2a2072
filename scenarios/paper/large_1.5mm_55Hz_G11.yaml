# SPEC.md §6, larger particles: diameter 1.5 mm instead of 0.11 mm, at
# bronze-on-top shaking (55 Hz, Gamma = 11; the amplitude, 0.90 mm, is not
# scaled). SPEC gives only the diameter; this scene scales the whole
# reference geometrically by s = 1.5 / 0.11 = 13.6364: radius, spread, box,
# bed and gas cells (4.500 mm, 25 across, one below and one above the box
# for its travel), the same 30,000 particles, so the bed is 89 mm high
# and the box as many diameters wide, deep (8.864 mm) and high as the
# reference. k_n is scaled by s^3 (to 5.071e+04 N/m) so that the contact time
# sqrt(m / k_n), and with it the paper's time step 2.08e-6 s, stays the same;
# a contact at a given speed then overlaps the same length, a smaller part of
# the radius (the paper found the same end states from k_n = 20 to 2000 N/m).
# The skin scales with the particles. These are our choices, not the paper's.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/large_1.5mm_55Hz_G11

components:
  bed:
    region_max: [112.5 mm, 8.86364 mm, 271.364 mm]
    groups:
      - {species: bronze, count: 7500, radius: 750 um, sigma: 102.273 um, clip: 3}
      - {species: glass, count: 22500, radius: 750 um, sigma: 102.273 um, clip: 3}
  box:
    hi: [112.5 mm, 8.86364 mm, 540 mm]
  gas:
    lo: [0, 0, -4.5 mm]
    hi: [112.5 mm, 8.86364 mm, 544.5 mm]
    cells: [25, 1, 122]
  contact:
    stiffness: 50713.7 N/m
    skin: 272.727 um
