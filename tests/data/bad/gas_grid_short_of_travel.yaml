# expect: gas_grid_short_of_travel.yaml:6:\d+: parameter .lo. of component .gas. \(compressible_gas\): the grid.s z range \[0, 0.0113\] m does not cover the box over its travel, \[-0.000903.*\] m
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: vibrating_box, hi: [8.25 mm, 0.65 mm, 10 mm], frequency: 55 Hz, gamma: 11}
  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [8.25 mm, 0.65 mm, 11.3 mm], cells: [25, 1, 34]}
