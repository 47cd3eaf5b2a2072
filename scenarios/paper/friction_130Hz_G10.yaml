# SPEC.md §6: friction between particles (mu_pp) and with the walls (mu_pw),
# each in {0, 0.1, 0.4}, at 130 Hz, Gamma = 10. This file states both at the
# reference 0.1; the nine combinations are a sweep:
#   granflow sweep scenarios/paper/friction_130Hz_G10.yaml \
#     --vary components.contact.friction=0,0.1,0.4 \
#     --vary components.contact.walls.0.friction=0,0.1,0.4
extends: air_130Hz_G10.yaml

simulation:
  output: runs/friction_130Hz_G10

components:
  contact:
    friction: 0.1                                                 # mu_pp
    walls: [{walls: [x_lo, x_hi, y_lo, y_hi, z_lo, z_hi], friction: 0.1}]   # mu_pw
