# SPEC.md §6: the air scene at 55 Hz, Gamma = 11 with only the lid porous
# (at 1 bar); the floor closed.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/porous_top_55Hz_G11

components:
  porous_lid: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}
