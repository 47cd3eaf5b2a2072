# expect: gas_boundary_without_gas.yaml:6:\d+: component 'porous': a gas boundary on wall z_lo needs a gas solver
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [8.25 mm, 0.65 mm, 10 mm]}
  porous: {type: prescribed_pressure, wall: z_lo, pressure: 1 bar}
