# SPEC.md §6: the air scene at 55 Hz, Gamma = 11 with only the floor porous
# (at 1 bar); the lid closed.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/porous_bottom_55Hz_G11

components:
  porous_floor: {type: prescribed_pressure, wall: z_lo, pressure: 1e5 Pa}
