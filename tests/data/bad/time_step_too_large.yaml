# expect: time_step_too_large.yaml:2:25: time step 6e-06 s exceeds the limit 5.2095[0-9]*e-06 s = 0.25 x the contact time 2.0838[0-9]*e-05 s of the lightest glass-glass pair \(m_eff = 8.798[0-9]*e-10 kg, k_n = 20 N/m, k_t = 6.4253[0-9]* N/m\) in component 'contact' \(linear_spring_dashpot\), set by stiffness = 20 \(SI\) at .*time_step_too_large.yaml:6:[0-9]+, restitution = 0.97 \(SI\) at .*time_step_too_large.yaml:6:[0-9]+ \(if one is mistyped.*\); lower time_step, or set simulation: allow_large_time_step: true
simulation: {time_step: 6e-6 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  box: {type: box, hi: [1 mm, 1 mm, 1 mm]}
  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.97, tangential_restitution: 0.33, friction: 0.1}
  integrator: {type: symplectic_euler}
  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 mm, 0.5 mm, 0.5 mm]}]}
