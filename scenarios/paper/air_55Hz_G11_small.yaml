# A small version of air_55Hz_G11.yaml for a first look: a tenth of the
# reference bed in a box a tenth as wide (0.825 mm: three gas cells of
# 0.275 mm across), 0.1 s of shaking. Not a validation run.
extends: air_55Hz_G11.yaml

simulation:
  end_time: 0.1 s
  output: runs/air_55Hz_G11_small
  settle: {max_time: 1 s, speed: 5 mm/s}
  checkpoint: {every: 48077, keep: 1}

components:
  bed:
    region_max: [0.825 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 750, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 2250, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [0.825 mm, 0.65 mm, 39.6 mm]
  gas:
    hi: [0.825 mm, 0.65 mm, 40.92 mm]
    cells: [3, 1, 128]
  segregation: {type: segregation, every: 481}
  series: {type: scalar_series, every: 481}
  snapshots: {type: hdf5, every: 4808}
