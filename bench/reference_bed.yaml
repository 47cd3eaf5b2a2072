# The reference bed of SPEC §2 without gas, for timing against the peers
# (bench/peers/): the shared settled bed (30,000 particles), shaken at 55 Hz,
# Gamma = 11, k_n = 20 N/m, k_t = 6.425 N/m, mu = 0.1, no tangential dashpot,
# e = 0.97, dt = 2.08e-6 s, neighbour skin 20 um, 10,000 steps, velocity Verlet.
# The box is the fixture's (12 mm high, as the peers run it) and is moved as a
# whole (vibrating_box) instead of the peers' equivalent box-frame gravity.
# The peers work in the box frame with gravity g_z(t) = -g - A w^2 sin(w t)
# (bench/data/README.md, bench/peers/README.md), which is a box moving as z = -A sin(w t), i.e.
# phase pi here; they start the bed at rest in that frame, so here the bed
# starts with the box's velocity at t = 0, -A w = -Gamma g / w = -0.312263 m/s:
# the same motion relative to the box.
# Differences from the peers: the normal damping follows e per pair (the peers
# use one damping rate for all pairs, so their e is 0.94-0.98 by pair).
simulation:
  time_step: 2.08e-6 s
  end_time: 0.0208 s        # 10,000 steps
  seed: 1
  output: runs/bench-reference-bed

species:
  bronze: {density: 8900 kg/m^3}
  glass:  {density: 2525 kg/m^3}

components:
  bed:
    type: lammps_data
    file: ../build/bench/bed_settled.data
    species: [bronze, glass]
    velocity: [0, 0, -0.312263 m/s]
  gravity: {type: gravity}
  box:
    type: vibrating_box
    hi: [8.25 mm, 0.65 mm, 12 mm]
    frequency: 55 Hz
    gamma: 11
    phase: 3.141592653589793
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    tangential_stiffness: 6.425 N/m
    restitution: 0.97
    tangential_restitution: 1      # no tangential dashpot, as in the peer runs
    friction: 0.1
    skin: 20 um
  integrator: {type: velocity_verlet}
  series: {type: scalar_series, every: 1000}
