# Candidate reduced scenes for the fast regression and the Gamma 9 series
# (issue 14 items 4 and 6; docs/validation.md, "The fast regression"): the
# reference scene in air at half of its width (base_half_width.yaml: 4.125 mm,
# 15000 particles; 12 gas cells across), for 1 s. Measured there against the
# reference.
extends: ../air_55Hz_G11.yaml
include: [base_half_width.yaml]

simulation:
  end_time: 1 s
  output: runs/air_55Hz_G11_half
  checkpoint: {every: 48077, keep: 1}

components:
  gas:
    hi: [4.125 mm, 0.65 mm, 40.92 mm]
    cells: [12, 1, 128]
