# SPEC.md §6, bed height: about 3.2 mm, half the reference: half the
# particles (3,750 bronze, 11,250 glass) in the reference box. At 55 Hz,
# Gamma = 11 (SPEC does not give the shaking).
extends: air_55Hz_G11.yaml

simulation:
  output: runs/bed_3.2mm_55Hz_G11

components:
  bed:
    groups:
      - {species: bronze, count: 3750, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 11250, radius: 55 um, sigma: 7.5 um, clip: 3}
