# expect: unknown_species.yaml:8:19: parameter 'species' of component 'p' \(particle_list\), particles item 1: unknown species 'glas'; did you mean 'glass'\? \(species: glass\)
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  p:
    type: particle_list
    particles:
      - {species: glas, radius: 55 um, position: [0, 0, 0]}
  integrator: {type: symplectic_euler}
