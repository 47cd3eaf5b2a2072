# Base of the free-particle examples: two species under gravity, no contacts.
# Scenes that extend this file change only what differs.
simulation:
  time_step: 1e-4 s
  end_time: 0.2 s
  seed: 42

species:
  bronze: {density: 8900 kg/m^3}
  glass:  {density: 2525 kg/m^3}

components:
  gravity:
    type: gravity
    g: [0, 0, -9.81 m/s^2]
  integrator:
    type: velocity_verlet
  series:
    type: scalar_series
    every: 100
