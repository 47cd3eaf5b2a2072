# expect: end_before_start.yaml:2:41: parameter 'end_time' of section 'simulation': end_time \(0.5 s\) must be after start_time \(1 s\)
simulation: {time_step: 1e-4, end_time: 0.5, start_time: 1}
