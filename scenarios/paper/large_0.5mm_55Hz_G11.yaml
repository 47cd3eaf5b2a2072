# SPEC.md §6, larger particles: diameter 0.5 mm instead of 0.11 mm, at
# bronze-on-top shaking (55 Hz, Gamma = 11; the amplitude, 0.90 mm, is not
# scaled). SPEC gives only the diameter; this scene scales the whole
# reference geometrically by s = 0.5 / 0.11 = 4.5455: radius, spread, box,
# bed and gas cells (1.500 mm, 25 across, one below and one above the box
# for its travel), the same 30,000 particles, so the bed is 30 mm high
# and the box as many diameters wide, deep (2.955 mm) and high as the
# reference. k_n is scaled by s^3 (to 1878 N/m) so that the contact time
# sqrt(m / k_n), and with it the paper's time step 2.08e-6 s, stays the same;
# a contact at a given speed then overlaps the same length, a smaller part of
# the radius (the paper found the same end states from k_n = 20 to 2000 N/m).
# The skin scales with the particles. These are our choices, not the paper's.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/large_0.5mm_55Hz_G11

components:
  bed:
    region_max: [37.5 mm, 2.95455 mm, 90.4545 mm]
    groups:
      - {species: bronze, count: 7500, radius: 250 um, sigma: 34.0909 um, clip: 3}
      - {species: glass, count: 22500, radius: 250 um, sigma: 34.0909 um, clip: 3}
  box:
    hi: [37.5 mm, 2.95455 mm, 180 mm]
  gas:
    lo: [0, 0, -1.5 mm]
    hi: [37.5 mm, 2.95455 mm, 181.5 mm]
    cells: [25, 1, 122]
  contact:
    stiffness: 1878.29 N/m
    skin: 90.9091 um
