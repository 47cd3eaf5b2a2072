# expect: gas_step_not_whole.yaml:6:\d+: parameter .interval. of component .gas. \(compressible_gas\): interval 2.5e-05 s is not a whole number of time steps
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [8.25 mm, 0.65 mm, 10 mm]}
  gas: {type: compressible_gas, interval: 2.5e-5 s, lo: [0, 0, 0], hi: [8.25 mm, 0.65 mm, 10 mm], cells: [25, 1, 30]}
