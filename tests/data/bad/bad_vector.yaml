# expect: bad_vector.yaml:5:25: parameter 'g' of component 'g' \(gravity\): expected a list of 3 numbers like \[0, 0, -9.81\]
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  g: {type: gravity, g: [0, -9.81]}
