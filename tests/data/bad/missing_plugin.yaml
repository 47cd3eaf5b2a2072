# expect: missing_plugin.yaml:2:17: plugin 'nosuch' not found: no file granflow_nosuch.so in .*plugins
plugins: {load: [nosuch]}
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
