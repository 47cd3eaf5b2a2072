# The reference scene at half of its width (4.125 mm, 15000 particles), to
# `include:` in a reduced scene (air_55Hz_G11_half.yaml, scan_G9_half.yaml;
# like base_air.yaml it is not a scene of its own): the bed and the box cut
# to half the width, a shorter settle, and the outputs' cadences. The gas
# grid's x extent and cells are the including scene's: 12 cells across,
# with the height its box travel needs.
simulation:
  settle: {max_time: 1 s, speed: 5 mm/s}

components:
  bed:
    region_max: [4.125 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 3750, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 11250, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [4.125 mm, 0.65 mm, 39.6 mm]
  segregation: {type: segregation, every: 2404}   # 0.005 s
  series: {type: scalar_series, every: 2404}
  snapshots: {type: hdf5, every: 24038}           # 0.05 s
