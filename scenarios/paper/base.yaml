# The reference parameters of SPEC.md §2 (Zeilstra, van der Hoef and Kuipers,
# PRE 77, 031309, 2008), each stated once here; every paper scene `extends:`
# this file and adds only what it changes (shaking, gas, outputs).
#
# Bed: 7,500 bronze and 22,500 glass spheres, radius 55 um with a Gaussian
# spread of 7.5 um (clipped at 3 sigma), randomly mixed, inserted without
# overlap over the lowest 19.9 mm of the box (inside it at any starting
# phase of the shaking: the core refuses particles through a wall at the
# start) and settled to rest before the run (about 6.5 mm high). Box 8.25 mm wide (x), 0.65 mm deep (y).
# Box height 80 mm. The paper does not give it; SPEC asks for a lid that is
# not part of the physics. Measured (docs/validation.md, row 1, box height):
# shaken in vacuum at Gamma = 11 with e = 0.97 the bed is a dense layer under
# a dilute granular gas that thins out upwards without a hard top. In the
# 80 mm box over 2 s, on average 30 particles were above 30 mm and 1.4
# above 60 mm; the lid was touched about six times, single particles, for
# 3e-6 of the floor's contact time (the vacuum scene's `wall_contacts`).
# A 20 mm lid (the first choice, after SPEC's 4-5 mm flight, which is with
# gas) was reached by the bed's top itself. A scene that shakes less, or
# has gas that damps the flight, may lower the lid if `wall_contacts` shows
# the same there.
# Contacts: linear spring-dashpot, k_n = 20 N/m, e = 0.97, b0 = 0.33,
# mu = 0.1, the same for every species pair and for the walls; k_t is
# derived, (2/7) k_n (pi^2 + ln^2 b0) / (pi^2 + ln^2 e) = 6.425 N/m.
# Integrator: first order (symplectic Euler), as the paper; dt = 2.08e-6 s.
# On its own this file settles the bed in a box at rest (gamma 0).
simulation:
  time_step: 2.08e-6 s
  end_time: 0.01 s
  seed: 2008
  settle: {max_time: 1 s, speed: 1 mm/s}

species:
  bronze: {density: 8900 kg/m^3}
  glass:  {density: 2525 kg/m^3}

components:
  bed:
    type: random_mixed
    arrangement: mixed
    attempts: 20000   # 30,000 spheres over the whole box is a packing of 0.21: the default 1000 attempts stop at 0.20
    region_min: [0, 0, 0]
    region_max: [8.25 mm, 0.65 mm, 19.9 mm]
    groups:
      - {species: bronze, count: 7500, radius: 55 um, sigma: 7.5 um, clip: 3}
      - {species: glass, count: 22500, radius: 55 um, sigma: 7.5 um, clip: 3}
  gravity: {type: gravity}
  box:
    type: vibrating_box
    hi: [8.25 mm, 0.65 mm, 80 mm]
    frequency: 55 Hz
    gamma: 0
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    restitution: 0.97
    tangential_restitution: 0.33
    friction: 0.1
    skin: 20 um
  integrator: {type: symplectic_euler}
  # The soft spring overlaps a lot in the impacts of a shaken bed: a contact
  # hit at speed v overlaps about v sqrt(m / k_n), which at v ~ 1 m/s is 0.17
  # of the radius for glass and 0.32 for bronze (measured: 0.29 on the floor
  # at Gamma = 11). That is the paper's model (it found the same end states
  # at k_n = 200 and 2000 N/m), so the watchdog's limit is raised from 0.25
  # to 0.6; above that the model itself is in doubt. The largest overlap is
  # in the series (watchdog.max_overlap_fraction).
  watchdog: {type: watchdog, max_overlap_fraction: 0.6}
