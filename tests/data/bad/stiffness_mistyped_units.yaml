# expect: stiffness_mistyped_units.yaml:2:25: time step 2.08e-06 s exceeds the limit .* k_n = 20000 N/m.* set by stiffness = 20000 \(SI\) at .*stiffness_mistyped_units.yaml:6:53, .*\(if one is mistyped, e.g. N/mm for N/m, which is 1000 times, correct it\)
simulation: {time_step: 2.08e-6 s, end_time: 1e-4 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [1 mm, 1 mm, 1 mm]}
  contact: {type: linear_spring_dashpot, stiffness: 20 N/mm, restitution: 0.97, friction: 0.1}
  integrator: {type: velocity_verlet}
  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 mm, 0.5 mm, 0.5 mm]}]}
