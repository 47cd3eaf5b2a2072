# expect: components_not_map.yaml:4:13: section 'components' must map instance names to component blocks, got a list
simulation: {time_step: 1e-4, end_time: 1}
species: {}
components: [gravity, velocity_verlet]
