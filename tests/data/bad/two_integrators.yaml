# expect: two_integrators.yaml:6:3: components 'euler' and 'verlet' are both integrators; a scene has exactly one
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  euler: {type: symplectic_euler}
  verlet: {type: velocity_verlet}
