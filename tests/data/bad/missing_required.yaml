# expect: missing_required.yaml:2:13: missing required parameter 'time_step' \(number \[s\]: particle time step
simulation: {end_time: 1 s}
