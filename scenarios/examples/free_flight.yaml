# One glass particle thrown at 45 degrees: its path is the analytic parabola
# x(t) = x0 + v0 t + g t^2 / 2 (exact to round-off with velocity Verlet).
extends: base_free_particles.yaml

simulation:
  output: runs/free_flight

components:
  thrown:
    type: particle_list
    particles:
      - {species: glass, radius: 55 um, position: [0, 0, 0], velocity: [1 m/s, 0, 1 m/s]}
