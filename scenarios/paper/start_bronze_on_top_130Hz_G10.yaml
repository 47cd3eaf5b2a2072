# SPEC.md §6, a segregated initial state: the glass inserted below, the
# bronze above (settled so), then shaken at 130 Hz, Gamma = 10, where a
# mixed start forms a sandwich: does this start end the same?
extends: air_130Hz_G10.yaml

simulation:
  output: runs/start_bronze_on_top_130Hz_G10

components:
  bed:
    arrangement: layered   # groups bottom to top in list order
    groups:
      - {species: glass, count: 22500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: bronze, count: 7500, radius: 55 um, sigma: 7.5 um, clip: 3}
