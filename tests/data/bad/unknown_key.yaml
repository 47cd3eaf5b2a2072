# expect: unknown_key.yaml:7:5: unknown key 'gg' in component 'g' \(gravity\): did you mean 'g'\?
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  g:
    type: gravity
    gg: [0, 0, -9.81]
