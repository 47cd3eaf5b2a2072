# Golden case of the beetstra drag closure (tests/golden/golden_test.cpp; the
# expected values are bed.expected.yaml beside it, rewritten by
# `bash tools/golden.sh beetstra_bed`). The same scene as the other closures'
# bed.yaml but for the drag line, so their expected files show how the
# closures differ.
# Eighteen glass and bronze particles, up to 10 % of the volume of a cell,
# on a lattice in air flowing up through the floor at 0.3 m/s (below the
# glass's terminal velocity, 0.64 m/s): the drag closure sees voidages from
# 0.9 to 1 and particle Reynolds numbers up to about 2, with two-way coupling
# (the drag slows the gas, the gas force moves the particles) and contacts
# among the particles and with the walls (a few). 2000 particle steps, 200 gas steps
# on a 2 x 5 grid.
simulation:
  time_step: 2e-6 s
  end_time: 4e-3 s
  seed: 3
  threads: 1  # the order of summation depends on the thread count

species:
  glass: {density: 2525 kg/m^3}
  bronze: {density: 8900 kg/m^3}

components:
  gravity: {type: gravity, g: [0, 0, -9.81 m/s^2]}
  box: {type: box, lo: [0, 0, 0], hi: [0.8 mm, 0.3 mm, 2 mm]}
  gas:
    type: compressible_gas
    every: 10
    dimensions: 2
    lo: [0, 0, 0]
    hi: [0.8 mm, 0.3 mm, 2 mm]
    cells: [2, 1, 5]
  inflow: {type: prescribed_inflow, wall: z_lo, superficial_velocity: 0.3 m/s}
  outlet: {type: prescribed_pressure, wall: z_hi}
  drag: {type: beetstra}
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    restitution: 0.8
    tangential_restitution: 0.5
    friction: 0.3
  integrator: {type: velocity_verlet}
  glass_bed:
    type: lattice
    species: glass
    count: 12
    radius: 55 um
    region_min: [0.06 mm, 0.06 mm, 0.06 mm]
    region_max: [0.74 mm, 0.24 mm, 0.6 mm]
    velocity_spread: 0.05 m/s
  bronze_bed:
    type: lattice
    species: bronze
    count: 6
    radius: 45 um
    region_min: [0.05 mm, 0.05 mm, 0.65 mm]
    region_max: [0.75 mm, 0.25 mm, 1 mm]
    velocity_spread: 0.05 m/s
  watchdog: {type: watchdog, every: 1}
