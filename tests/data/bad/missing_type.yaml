# expect: missing_type.yaml:5:3: component 'g': missing .type:.
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  g: {g: [0, 0, -9.81]}
