# SPEC.md §1 and §6: the reference bed shaken in air at 55 Hz, Gamma = 11:
# the vacuum scene (vacuum_55Hz_G11.yaml) plus the gas (base_air.yaml) in a
# lower box. Expected (Zeilstra et al. 2008): bronze rises to the top within
# a few seconds. This issue's run: at least 1 s, reported in
# docs/validation.md against the vacuum run (flight, gap, pressure under the
# bed, mixing index); the reproduction itself is its own issue.
#
# Box height 39.6 mm (120 gas cells). SPEC expects the gas to keep the bed's
# flight to 4-5 mm; the vacuum scene needed 80 mm for its granular gas. The
# run's wall_contacts line says how much the lid took part (docs/validation.md).
extends: vacuum_55Hz_G11.yaml
include: [base_air.yaml]

simulation:
  end_time: 1 s
  output: runs/air_55Hz_G11
  checkpoint: {every: 48077, wall_interval: 900, keep: 2}   # about every 0.1 s, and every 15 min of wall time

components:
  box:
    hi: [8.25 mm, 0.65 mm, 39.6 mm]
  # Through a cycle (0.018 s): the bed's bottom and top every 0.0005 s (the
  # gap under the bed is bed_bottom minus the floor, A sin(w t - pi/2)), with
  # the gas's floor pressure, in cycle.csv.
  cycle: {type: segregation, every: 240}
  cycle_series: {type: scalar_series, every: 240, file: cycle.csv}
