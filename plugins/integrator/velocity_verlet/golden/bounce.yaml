# Golden case of velocity_verlet (tests/golden/golden_test.cpp; the expected values
# are bounce.expected.yaml beside it, rewritten by
# `bash tools/golden.sh velocity_verlet_bounce`). The same scene as the other
# integrator's bounce.yaml but for the integrator line, so the two expected
# files show how the schemes differ.
# Six 1 mm glass and bronze beads in a small box under gravity: one in free
# flight (velocity Verlet follows the parabola to round-off, symplectic Euler
# is off by g t dt / 2), two dropped on the floor to bounce with spin and
# friction, one dropped on a bead resting on the floor (a stack), one thrown
# at a side wall. Linear spring-dashpot contacts of about 1e-3 s = 50 steps;
# 2000 steps (0.04 s) hold the impacts, the rebounds and the second landings.
simulation:
  time_step: 2e-5 s
  end_time: 0.04 s
  threads: 1  # the order of summation depends on the thread count

species:
  glass: {density: 2525 kg/m^3}
  bronze: {density: 8900 kg/m^3}

components:
  gravity: {type: gravity, g: [0, 0, -9.81 m/s^2]}
  box: {type: box, lo: [0, 0, 0], hi: [8 mm, 8 mm, 6 mm]}
  contact:
    type: linear_spring_dashpot
    stiffness: 50 N/m
    restitution: 0.9
    tangential_restitution: 0.5
    friction: 0.4
  integrator: {type: velocity_verlet}
  particles:
    type: particle_list
    particles:
      # free flight: thrown up, still in the air at the end
      - {species: glass, radius: 1 mm, position: [1.5 mm, 6.5 mm, 2 mm], velocity: [0.01, -0.01, 0.18]}
      # dropped on the floor, sliding and spinning
      - {species: glass, radius: 1 mm, position: [2 mm, 2 mm, 1.5 mm], velocity: [0.05, 0, -0.1],
         angular_velocity: [0, 0, 20]}
      - {species: bronze, radius: 1 mm, position: [5 mm, 2 mm, 1.8 mm], velocity: [0, 0.03, 0],
         angular_velocity: [-30, 0, 0]}
      # on the floor (5 um overlap; it sinks to 7 um under its weight), and one
      # dropped on it off-centre
      - {species: bronze, radius: 1 mm, position: [4 mm, 5.5 mm, 0.995 mm]}
      - {species: glass, radius: 1 mm, position: [4.3 mm, 5.5 mm, 3.2 mm], velocity: [0, 0, -0.05]}
      # thrown at the x_hi wall
      - {species: glass, radius: 1 mm, position: [6.6 mm, 3.5 mm, 3.5 mm], velocity: [0.1, 0, 0.05],
         angular_velocity: [0, 10, 0]}
  watchdog: {type: watchdog, every: 1}
