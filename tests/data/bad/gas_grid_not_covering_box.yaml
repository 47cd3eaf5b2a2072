# expect: gas_grid_not_covering_box.yaml:7:\d+: parameter .hi. of component .gas. \(compressible_gas\): the grid.s x range \[0, 0.008\] m is not the box.s \[0, 0.00825\] m: the grid must cover the box
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: vibrating_box, hi: [8.25 mm, 0.65 mm, 10 mm], frequency: 55 Hz, gamma: 11}
  gas:
    {type: compressible_gas, lo: [0, 0, -1.32 mm], hi: [8 mm, 0.65 mm, 11.32 mm], cells: [25, 1, 38]}
