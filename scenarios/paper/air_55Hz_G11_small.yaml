# A small version of air_55Hz_G11.yaml, the README's default scene and the
# test suite's fast regression (tests/regression/): a tenth of the reference
# bed in a box a tenth as wide (0.825 mm: three gas cells of 0.275 mm
# across), 0.4 s of shaking, by which the bronze has started to rise (Lacey
# index about 0.76, bronze classified on top; in vacuum,
# vacuum_55Hz_G11_small.yaml stays at 0.98). Not a reproduction: in this
# narrow box a second bronze layer gathers on the floor, which the
# reference bed does not show (docs/validation.md, "The fast regression").
extends: air_55Hz_G11.yaml

simulation:
  end_time: 0.4 s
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
