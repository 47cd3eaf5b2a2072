# expect: duplicate_key.yaml:4:1: duplicate key 'simulation'
simulation: {time_step: 1e-4, end_time: 1}
species: {}
simulation: {time_step: 1e-4, end_time: 2}
