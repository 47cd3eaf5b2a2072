# expect: wrong_type.yaml:2:41: parameter 'end_time' of section 'simulation': 'soon' is not a number
simulation: {time_step: 1e-4, end_time: soon}
