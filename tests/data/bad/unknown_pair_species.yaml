# expect: unknown_pair_species.yaml:6:[0-9]+: parameter 'species' of component 'contact' \(linear_spring_dashpot\), pairs item 1: unknown species 'brnze'; did you mean 'bronze'\?
simulation: {time_step: 1e-6 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}, bronze: {density: 8900 kg/m^3}}
components:
  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9,
            pairs: [{species: [brnze, glass], restitution: 0.4}]}
