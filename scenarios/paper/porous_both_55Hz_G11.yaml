# SPEC.md §1 and §6: the air scene at 55 Hz, Gamma = 11 (air_55Hz_G11.yaml)
# with both plates porous at 1 bar: the gas flows freely through the floor
# and the lid, so no pressure builds up under the bed. Expected (Zeilstra et
# al. 2008): no segregation. The particles still see solid plates.
extends: air_55Hz_G11.yaml

simulation:
  output: runs/porous_both_55Hz_G11

components:
  porous_floor: {type: prescribed_pressure, wall: z_lo, pressure: 1e5 Pa}
  porous_lid: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}
