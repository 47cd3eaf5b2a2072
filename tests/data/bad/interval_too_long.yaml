# expect: interval_too_long.yaml:4:43: parameter 'interval' of component 'series' \(scalar_series\): interval 2.5e\+65 s is 1.201923077e\+71 time steps; at most 1e15 are allowed
simulation: {time_step: 2.08e-6 s, end_time: 1e-3 s}
components:
  series: {type: scalar_series, interval: 2.5e65 s}
