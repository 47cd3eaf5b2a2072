# expect: shaking_overdetermined.yaml:5:108: parameter 'gamma' of component 'shaker' \(vibrating_box\): give exactly one of `amplitude` and `gamma`
simulation: {time_step: 1e-6 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  shaker: {type: vibrating_box, hi: [8.25 mm, 0.65 mm, 20 mm], frequency: 55 Hz, amplitude: 0.9 mm, gamma: 11}
