# The scene the checkpoint fuzzers restore into (docs/fuzzing.md): small, so
# that a checkpoint of it is a small file, but with every kind of state a
# checkpoint holds: moving walls and their contact history, friction (the
# tangential history), the RNG, scalar and vector diagnostics, components
# with state of their own and a 2D gas grid with its drag.
simulation:
  time_step: 2.08e-6 s
  end_time: 1e-3 s
  seed: 7
  threads: 1
species:
  bronze: {density: 8900 kg/m^3}
  glass: {density: 2525 kg/m^3}
components:
  fill:
    type: random_mixed
    region_min: [0, 0, 0]
    region_max: [0.5 mm, 0.3 mm, 0.6 mm]
    groups:
      - {species: bronze, count: 4, radius: 55 um, sigma: 5 um}
      - {species: glass, count: 6, radius: 55 um, sigma: 5 um}
  gravity: {type: gravity}
  box: {type: vibrating_box, hi: [0.5 mm, 0.3 mm, 2 mm], frequency: 55 Hz, gamma: 11}
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    restitution: 0.9
    tangential_restitution: 0.5
    friction: 0.5
    skin: 10 um
  integrator: {type: velocity_verlet}
  gas:
    type: compressible_gas
    every: 12
    dimensions: 2
    lo: [0, 0, -1.2 mm]
    hi: [0.5 mm, 0.3 mm, 3.2 mm]
    cells: [2, 1, 8]
    viscosity: 1.8e-5 Pa s
    pressure: 1e5 Pa
    density: 1.2 kg/m^3
  drag: {type: ergun_wen_yu}
  watchdog: {type: watchdog, every: 10}
  seg: {type: segregation, every: 5, bins: 2}
  walls: {type: wall_contacts, every: 5}
