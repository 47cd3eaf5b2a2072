# expect: negative_time_step.yaml:2:25: parameter 'time_step' .*value -1e-4 is out of range; allowed: > 0
simulation: {time_step: -1e-4, end_time: 1 s}
