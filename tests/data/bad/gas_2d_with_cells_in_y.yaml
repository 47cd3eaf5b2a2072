# expect: gas_2d_with_cells_in_y.yaml:6:\d+: parameter .cells. of component .gas. \(compressible_gas\): a 2D grid has one cell in y, not 2: use cells: \[25, 1, 38\], or dimensions: 3
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [8.25 mm, 0.65 mm, 10 mm]}
  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [8.25 mm, 0.65 mm, 10 mm], cells: [25, 2, 38]}
