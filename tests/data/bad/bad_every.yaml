# expect: bad_every.yaml:5:35: parameter 'every' of component 's' \(scalar_series\): expected an integer, got '1.5'
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  s: {type: scalar_series, every: 1.5}
