# One glass sphere (d = 110 um) settling in still air at 1 bar.
# Terminal velocity v_t = (m - rho_g V) g / (3 pi mu d) = 0.925 m/s (with
# the buoyancy of the hydrostatic air); relaxation time tau = 0.094 s, so
# after 1 s (10.6 tau) v = v_t to 3e-5. The gas is one-way coupled
# (`two_way: false`): the still air of the textbook, which one particle's
# drag does not set moving.
simulation: {time_step: 1e-4 s, end_time: 1 s, output: runs/settling}
species:
  glass: {density: 2525 kg/m^3}
components:
  gravity: {type: gravity}
  box: {type: box, hi: [4 mm, 0.65 mm, 1.2 m]}
  gas:
    type: compressible_gas
    every: 1
    lo: [0, 0, 0]
    hi: [4 mm, 0.65 mm, 1.2 m]
    cells: [1, 1, 120]
    two_way: false
  drag: {type: stokes_drag}
  integrator: {type: velocity_verlet}
  particle:
    type: particle_list
    particles: [{species: glass, radius: 55 um, position: [2 mm, 0.325 mm, 1.19 m]}]
  series: {type: scalar_series, every: 1000}
