# SPEC.md §2: friction switched off on some walls only, here the two large
# faces of the pseudo-2D box (y_lo, y_hi, 0.65 mm apart), which the bed
# rubs against most; mu = 0.1 elsewhere. At 130 Hz, Gamma = 10.
extends: air_130Hz_G10.yaml

simulation:
  output: runs/friction_off_large_faces_130Hz_G10

components:
  contact:
    walls: [{walls: [y_lo, y_hi], friction: 0}]
