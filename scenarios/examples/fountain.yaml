# The default scene: 4,000 free particles (bronze and glass) thrown upwards
# from a lattice with seeded random velocities, flying on parabolas under
# gravity. No contacts yet (the particle engine comes in a later issue).
extends: base_free_particles.yaml

simulation:
  end_time: 0.5 s
  output: runs/fountain

components:
  bronze_cloud:
    type: lattice
    species: bronze
    count: 1000
    radius: 55 um
    region_min: [0, 0, 0]
    region_max: [8.25 mm, 0.65 mm, 3 mm]
    velocity: [0, 0, 1.5 m/s]
    velocity_spread: 0.2 m/s
  glass_cloud:
    type: lattice
    species: glass
    count: 3000
    radius: 55 um
    region_min: [0, 0, 3.5 mm]
    region_max: [8.25 mm, 0.65 mm, 6.5 mm]
    velocity: [0, 0, 1.5 m/s]
    velocity_spread: 0.2 m/s
