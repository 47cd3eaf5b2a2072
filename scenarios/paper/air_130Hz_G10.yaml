# SPEC.md §1 and §6: the reference bed shaken in air at 130 Hz, Gamma = 10
# (A = 0.147 mm, less than a gas cell). Expected (Zeilstra et al. 2008): a
# glass-bronze-glass sandwich in roughly 10 s, stable for at least 60 s.
# The box and gas as air_55Hz_G11.yaml.
extends: air_55Hz_G11.yaml

simulation:
  end_time: 15 s
  output: runs/air_130Hz_G10

components:
  box:
    frequency: 130 Hz
    gamma: 10
