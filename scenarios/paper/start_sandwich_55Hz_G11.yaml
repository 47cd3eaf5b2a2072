# SPEC.md §6, a segregated initial state: a glass-bronze-glass sandwich
# (half the glass below the bronze, half above), settled, then shaken at
# 55 Hz, Gamma = 11, where a mixed start puts the bronze on top.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/start_sandwich_55Hz_G11

components:
  bed:
    arrangement: layered   # groups bottom to top in list order
    groups:
      - {species: glass, count: 11250, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: bronze, count: 7500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 11250, radius: 55 um, sigma: 7.5 um, clip: 3}
