# expect: ^granflow: error: .*malformed_yaml.yaml:3:[0-9]+: malformed YAML: 
simulation: {time_step: 1e-4 s, end_time: 1 s
components: {}
