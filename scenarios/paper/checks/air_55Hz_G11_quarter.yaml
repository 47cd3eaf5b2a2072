# Candidate reduced scenes for the fast regression and the Gamma 9 series
# (issue 14 items 4 and 6; docs/validation.md, "The fast regression"): the
# reference scene in air at a quarter of its width (2.0625 mm, 7500 particles,
# 6 gas cells across), for 1.5 s. Measured there against the reference.
extends: ../air_55Hz_G11.yaml

simulation:
  end_time: 1.5 s
  output: runs/air_55Hz_G11_quarter
  settle: {max_time: 1 s, speed: 5 mm/s}
  checkpoint: {every: 48077, keep: 1}

components:
  bed:
    region_max: [2.0625 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 1875, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 5625, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [2.0625 mm, 0.65 mm, 39.6 mm]
  gas:
    hi: [2.0625 mm, 0.65 mm, 40.92 mm]
    cells: [6, 1, 128]
  segregation: {type: segregation, every: 2404}   # 0.005 s
  series: {type: scalar_series, every: 2404}
  snapshots: {type: hdf5, every: 24038}           # 0.05 s
