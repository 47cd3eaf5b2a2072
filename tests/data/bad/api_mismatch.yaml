# expect: api_mismatch.yaml:5:13: component 'x': plugin '.*granflow_api_mismatch.so' was built against plugin API version 999, but this granflow .* provides API version [0-9]+; rebuild the plugin
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  x: {type: api_mismatch}
