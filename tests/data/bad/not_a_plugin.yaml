# expect: not_a_plugin.yaml:2:17: '.*granflow_not_a_plugin.so' is a shared library but not a granflow plugin
plugins: {load: [not_a_plugin]}
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
