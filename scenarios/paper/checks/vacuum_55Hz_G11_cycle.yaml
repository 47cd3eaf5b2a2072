# The vacuum scene sampled through the cycle like the air scene (bed bottom
# and top every 0.0005 s in cycle.csv), for 1 s: the comparison of
# docs/validation.md row 2 (what the gas does to the bed). The same bed,
# settled the same way, as air_55Hz_G11.yaml (whose gas does not act while
# the bed settles); the box is the vacuum scene's 80 mm.
extends: ../vacuum_55Hz_G11.yaml

simulation:
  end_time: 1 s
  output: runs/vacuum_55Hz_G11_cycle
  checkpoint: {every: 48077, wall_interval: 900, keep: 1}

components:
  cycle: {type: segregation, every: 240}
  cycle_series: {type: scalar_series, every: 240, file: cycle.csv}
