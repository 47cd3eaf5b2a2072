# SPEC.md §6, the phase-diagram scan: the reference bed in air at Gamma = 9,
# f from 25 to 200 Hz in 25 Hz steps (with air_55Hz_G11.yaml and
# air_130Hz_G10.yaml, the paper's two other points). One scene for the whole
# scan; the frequency is the sweep's:
#   granflow sweep scenarios/paper/scan_G9.yaml \
#     --vary components.box.frequency=25,50,75,100,125,150,175,200
# Alone it runs the scan's first point, 25 Hz.
#
# The amplitude A = Gamma g / (2 pi f)^2 is 3.58 mm at 25 Hz (0.056 mm at
# 200 Hz): the gas grid reaches 12 cells (3.96 mm) below and above the box
# at rest, so that it covers the box over its whole travel at every point.
# 15 s: the time the 130 Hz sandwich needs (SPEC §1), and more than the
# 55 Hz bronze-on-top needs.
extends: air_55Hz_G11.yaml

simulation:
  end_time: 15 s
  output: runs/scan_G9

components:
  box:
    frequency: 25 Hz
    gamma: 9
  gas:
    lo: [0, 0, -3.96 mm]
    hi: [8.25 mm, 0.65 mm, 43.56 mm]
    cells: [25, 1, 144]
