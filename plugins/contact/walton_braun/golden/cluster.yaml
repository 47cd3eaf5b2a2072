# Golden case of walton_braun (tests/golden/golden_test.cpp; the expected
# values are cluster.expected.yaml beside it, rewritten by
# `bash tools/golden.sh walton_braun_cluster`).
# The particles of linear_spring_dashpot's cluster case with the hysteretic
# law: contacts that load, unload and reload below their largest overlap
# (the law's memory, carried per contact and per wall), stick and slide,
# with a species pair and a wall of their own, and a skin so thin that the
# neighbour list is rebuilt, and the history renumbered, every few steps.
simulation:
  time_step: 1e-7 s
  end_time: 3e-4 s
  threads: 1  # the order of summation depends on the thread count

species:
  glass: {density: 2525 kg/m^3}
  bronze: {density: 8900 kg/m^3}

components:
  gravity: {type: gravity, g: [0, 0, -9.81 m/s^2]}
  box: {type: box, lo: [0, 0, 0], hi: [0.5 mm, 0.5 mm, 0.5 mm]}
  contact:
    type: walton_braun
    loading_stiffness: 20 N/m
    restitution: 0.8
    friction: 0.3
    skin: 20 nm  # rebuilt every few steps: the largest overlap is carried over rebuilds
    pairs: [{species: [glass, bronze], restitution: 0.6, friction: 0.15}]
    walls: [{walls: [z_lo], loading_stiffness: 40 N/m, tangential_stiffness: 10 N/m, friction: 0.5}]
  integrator: {type: velocity_verlet}
  particles:
    type: particle_list
    particles:
      # on the floor (0.5-1 um overlap), sliding into 1, which spins about z
      - {species: glass, radius: 55 um, position: [100 um, 100 um, 54 um], velocity: [0.2, 0, -0.05]}
      - {species: bronze, radius: 45 um, position: [199 um, 100 um, 44.5 um], velocity: [-0.1, 0.05, 0],
         angular_velocity: [0, 0, 2000]}
      # resting on 0 (1.8 um overlap), pushed down and spinning about x
      - {species: glass, radius: 55 um, position: [150 um, 100 um, 150 um], velocity: [0, 0, -0.2],
         angular_velocity: [1000, 0, 0]}
      # free until it hits the floor obliquely after ~1800 steps
      - {species: bronze, radius: 45 um, position: [300 um, 300 um, 100 um], velocity: [0.3, 0.1, -0.3]}
      # pressed into the x_hi wall with spin about y; 5 hits it from behind
      - {species: glass, radius: 55 um, position: [445.5 um, 250 um, 250 um], velocity: [0.1, 0, 0],
         angular_velocity: [0, 500, 0]}
      - {species: glass, radius: 55 um, position: [330 um, 250 um, 250 um], velocity: [0.2, 0, 0.02]}
      # in free flight under gravity the whole time
      - {species: bronze, radius: 45 um, position: [250 um, 100 um, 300 um], velocity: [0, -0.1, 0.1]}
  watchdog: {type: watchdog, every: 1}
  wall_contacts: {type: wall_contacts, every: 1, walls: [z_lo, x_hi]}
