# The half-width candidate (air_55Hz_G11_half.yaml: 4.125 mm, 15000
# particles, 12 gas cells across) at 130 Hz, Gamma = 10, to be compared with
# the reference scene's run (docs/validation.md row 7) before it stands in
# for the reference in the Gamma 9 series (issue 14 item 4). At 55 Hz it
# gave the reference's outcome, but a cleaner separation (docs/validation.md,
# "The fast regression").
extends: air_55Hz_G11_half.yaml

simulation:
  end_time: 15 s
  output: runs/air_130Hz_G10_half

components:
  box:
    frequency: 130 Hz
    gamma: 10
