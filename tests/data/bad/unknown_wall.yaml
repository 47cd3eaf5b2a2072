# expect: unknown_wall.yaml:7:29: parameter 'walls' of component 'contact' \(linear_spring_dashpot\), walls item 1: no wall named 'z_low'; did you mean 'z_lo'\? \(walls: x_lo, x_hi, y_lo, y_hi, z_lo, z_hi\)
simulation: {time_step: 1e-6 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [1 mm, 1 mm, 1 mm]}
  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9,
            walls: [{walls: [z_low], friction: 0}]}
  integrator: {type: velocity_verlet}
  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 mm, 0.5 mm, 0.5 mm]}]}
