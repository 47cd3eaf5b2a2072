# SPEC.md §6: nearly elastic contacts, e = 0.995 for every pair and wall
# (k_t derived from it, SPEC §2), at 55 Hz, Gamma = 11.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/restitution_0995_55Hz_G11

components:
  contact:
    restitution: 0.995
