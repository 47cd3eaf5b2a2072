# expect: unknown_component.yaml:6:11: component 'g': unknown component type 'gravty'; did you mean 'gravity'\? \(available: .*gravity
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  g:
    type: gravty
