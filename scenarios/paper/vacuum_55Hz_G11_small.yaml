# A small version of vacuum_55Hz_G11.yaml for a first look (the README's
# first command): a tenth of the reference bed, 3,000 particles in a box a
# tenth as wide (0.825 mm; the same depth, species ratio and so the same bed
# height, about 6.5 mm), 0.1 s of shaking (5.5 cycles). About a minute on
# one core, most of it settling. Not a validation run: the box is narrow and
# the run short.
extends: vacuum_55Hz_G11.yaml

simulation:
  end_time: 0.1 s
  output: runs/vacuum_55Hz_G11_small
  settle: {max_time: 1 s, speed: 5 mm/s}   # a first look: rest to 5 mm/s is enough

components:
  bed:
    region_max: [0.825 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 750, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 2250, radius: 55 um, sigma: 7.5 um, clip: 3}
  box:
    hi: [0.825 mm, 0.65 mm, 80 mm]
  segregation: {type: segregation, every: 481}  # 0.001 s
  series: {type: scalar_series, every: 481}   # 0.001 s (0.00100048 s)
  snapshots: {type: hdf5, every: 4808}        # 0.01 s (0.01000064 s)
