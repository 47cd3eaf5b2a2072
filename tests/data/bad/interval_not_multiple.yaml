# expect: interval_not_multiple.yaml:4:43: parameter 'interval' of component 'series' \(scalar_series\): interval 2.5e-05 s is not a whole number of time steps \(2.08e-06 s\): the ratio is 12.01923077; use .every: 12.
simulation: {time_step: 2.08e-6 s, end_time: 1e-3 s}
components:
  series: {type: scalar_series, interval: 2.5e-5 s}
