# expect: wrong_unit.yaml:2:25: parameter 'time_step' of section 'simulation': '1e-4 m' has dimension \[m\] but the parameter is in s \[s\]
simulation: {time_step: 1e-4 m, end_time: 1 s}
