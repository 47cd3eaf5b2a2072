# expect: duplicate_component.yaml:2:17: component name 'gravity' is registered twice: by plugin 'gravity' and by plugin 'duplicate_gravity'
plugins: {load: [gravity, duplicate_gravity]}
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
