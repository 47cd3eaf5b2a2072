# One glass sphere (d = 110 um) settling in still air at 1 bar.
# Stokes terminal velocity: v_t = m g / (3 pi mu d) = 0.925 m/s; relaxation
# time tau = 0.094 s, so after 1 s (10.6 tau) v = v_t to 3e-5.
simulation: {time_step: 1e-4 s, end_time: 1 s, output: runs/settling}
species:
  glass: {density: 2525 kg/m^3}
components:
  gravity: {type: gravity}
  drag: {type: stokes_drag, viscosity: 1.8e-5 Pa s}
  integrator: {type: velocity_verlet}
  particle:
    type: particle_list
    particles: [{species: glass, radius: 55 um, position: [0, 0, 0]}]
  series: {type: scalar_series, every: 1000}
