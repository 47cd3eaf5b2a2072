# expect: zero_time_step.yaml:2:25: parameter 'time_step' of section 'simulation': value 0 s is out of range; allowed: > 0
simulation: {time_step: 0 s, end_time: 1 s}
