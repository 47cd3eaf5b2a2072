# SPEC.md §6: no gravity, in a box 16 mm high, shaken as at 55 Hz,
# Gamma = 11 (A = 0.90 mm: Gamma is turned into an amplitude with the box's
# g = 9.81 m/s^2, not with the scene's gravity, which is off). The
# particles are inserted at rest over the lowest 15 mm (the box's top is at
# 15.1 mm at the start, phase -pi/2); with nothing pulling them down they
# stay where they are put, so the settling ends at its first check.
# The gas grid covers 16 mm plus the travel: -1.32 to 17.49 mm, 57 cells.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/zero_gravity_55Hz_G11

components:
  gravity: {g: [0, 0, 0]}
  bed:
    region_max: [8.25 mm, 0.65 mm, 15 mm]
  box:
    hi: [8.25 mm, 0.65 mm, 16 mm]
  gas:
    hi: [8.25 mm, 0.65 mm, 17.49 mm]
    cells: [25, 1, 57]
