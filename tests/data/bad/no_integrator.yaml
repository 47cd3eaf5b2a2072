# expect: no_integrator.yaml:[0-9]+:[0-9]+: the scene inserts particles but has no integrator
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  p:
    type: particle_list
    particles: [{species: glass, radius: 55 um, position: [0, 0, 0]}]
