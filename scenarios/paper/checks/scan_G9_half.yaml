# The Gamma = 9 frequency scan (scan_G9.yaml) at half the reference width
# (base_half_width.yaml: 4.125 mm, 15000 particles; 12 gas cells across, as
# air_55Hz_G11_half.yaml), for issue 14 item 4 where the reference size
# takes too long. At 55 Hz Gamma 11 the half width gave the reference's
# outcome (bronze on top) but a cleaner separation, so it stands in for the
# classification only; the same check at 130 Hz Gamma 10 is
# air_130Hz_G10_half.yaml (docs/validation.md, "The fast regression"). The
# frequency is the sweep's:
#   granflow sweep scenarios/paper/checks/scan_G9_half.yaml \
#     --vary components.box.frequency=25,50,75,100,125,150,175,200
# About 1.1e11 particle-steps a point for 15 s (3 hours at 1e7 a second).
extends: ../scan_G9.yaml
include: [base_half_width.yaml]

simulation:
  output: runs/scan_G9_half

components:
  gas:
    hi: [4.125 mm, 0.65 mm, 43.56 mm]
    cells: [12, 1, 144]
