# expect: gas_porous_wall_no_such_side.yaml:7:\d+: parameter 'wall' of component 'porous' \(prescribed_pressure\): 'x_lo' is not one of \{z_lo, z_hi\}
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [8.25 mm, 0.65 mm, 10 mm]}
  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [8.25 mm, 0.65 mm, 10 mm], cells: [25, 1, 30]}
  porous: {type: prescribed_pressure, wall: x_lo, pressure: 1 bar}
