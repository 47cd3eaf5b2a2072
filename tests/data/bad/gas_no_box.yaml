# expect: gas_no_box.yaml:5:8: component .gas. \(compressible_gas\): the gas solver needs a box
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [8.25 mm, 0.65 mm, 10 mm], cells: [25, 1, 30]}
  box: {type: box, hi: [8.25 mm, 0.65 mm, 10 mm]}
