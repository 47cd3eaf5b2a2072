# SPEC.md §6, larger particles: diameter 2 mm instead of 0.11 mm, at
# bronze-on-top shaking (55 Hz, Gamma = 11; the amplitude, 0.90 mm, is not
# scaled). SPEC gives only the diameter; this scene scales the whole
# reference geometrically by s = 2 / 0.11 = 18.1818: radius, spread, box,
# bed and gas cells (6.000 mm, 25 across, one below and one above the box
# for its travel), the same 30,000 particles, so the bed is 118 mm high
# and the box as many diameters wide, deep (11.818 mm) and high as the
# reference. k_n is scaled by s^3 (to 1.202e+05 N/m) so that the contact time
# sqrt(m / k_n), and with it the paper's time step 2.08e-6 s, stays the same;
# a contact at a given speed then overlaps the same length, a smaller part of
# the radius (the paper found the same end states from k_n = 20 to 2000 N/m).
# The skin scales with the particles. These are our choices, not the paper's.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/large_2mm_55Hz_G11

components:
  bed:
    region_max: [150 mm, 11.8182 mm, 361.818 mm]
    groups:
      - {species: bronze, count: 7500, radius: 1000 um, sigma: 136.364 um, clip: 3}
      - {species: glass, count: 22500, radius: 1000 um, sigma: 136.364 um, clip: 3}
  box:
    hi: [150 mm, 11.8182 mm, 720 mm]
  gas:
    lo: [0, 0, -6 mm]
    hi: [150 mm, 11.8182 mm, 726 mm]
    cells: [25, 1, 122]
  contact:
    stiffness: 120210 N/m
    skin: 363.636 um
