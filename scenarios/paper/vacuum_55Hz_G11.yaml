# SPEC.md §1 and §6: the reference bed shaken in vacuum (no gas) at 55 Hz,
# Gamma = 11. Expected (Zeilstra et al. 2008): no segregation; the bed stays
# mixed. At least 2 s of shaking (110 cycles).
extends: base.yaml

simulation:
  end_time: 2 s
  output: runs/vacuum_55Hz_G11
  checkpoint: {every: 48077, keep: 2}   # about every 0.1 s (see the rates below)

components:
  box:
    frequency: 55 Hz
    gamma: 11
    # Start at the lowest point, at rest: z = A sin(w t - pi/2). The settled
    # bed rests on a still floor; starting at phase 0 instead, the floor would
    # hit it at its full speed A w = 0.31 m/s and throw the bed 8 mm up.
    phase: -1.5707963267948966
  # dt = 2.08e-6 s does not divide 0.01 s or 0.1 s: rates in whole steps.
  # The analysis comes before the writers, so their rows hold its values.
  segregation: {type: segregation, every: 4808}  # 0.01 s; bronze is the heavy species
  # Is the lid out of the physics? Contacts with the lid against the floor's;
  # every 10 steps sees each contact (one lasts about 14 steps).
  walls: {type: wall_contacts, every: 10, walls: [z_hi, z_lo]}
  series: {type: scalar_series, every: 4808}    # 0.01 s (0.01000064 s)
  snapshots: {type: hdf5, every: 48077}         # 0.1 s (0.10000016 s)
