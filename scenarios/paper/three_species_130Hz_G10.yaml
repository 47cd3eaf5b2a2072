# SPEC.md §6, three species: bronze (8900 kg/m^3), "X" (6000) and glass
# (2525), 5,000 / 5,000 / 20,000 particles of radius 55 um, randomly mixed,
# in the reference box, at 130 Hz, Gamma = 10 (one of SPEC's three
# shakings for this bed; three_species_*.yaml are the others). The
# segregation analysis classifies bronze, the densest; each species' mean
# height is in the series.
extends: air_55Hz_G11.yaml

simulation:
  end_time: 15 s
  output: runs/three_species_130Hz_G10

species:
  X: {density: 6000 kg/m^3}

components:
  box:
    frequency: 130 Hz
    gamma: 10
  bed:
    groups:
      - {species: bronze, count: 5000, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: X, count: 5000, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 20000, radius: 55 um, sigma: 7.5 um, clip: 3}
