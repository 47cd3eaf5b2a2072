# The coupled reference scene for the gas benchmark (issue 10): the shared
# settled bed (30,000 particles) in the air scene's box (8.25 x 0.65 x 39.6
# mm) and gas grid (25 x 1 x 128 cells of 0.33 mm, gas step 12 particle
# steps), shaken at 55 Hz, Gamma = 11, the paper's closure and integrator;
# the same contacts as bench/reference_bed.yaml. bench/run_coupled_scene.sh
# runs it with and without the gas (same particles) and compares.
simulation:
  time_step: 2.08e-6 s
  end_time: 0.0208 s        # 10,000 steps
  seed: 1
  output: runs/bench-coupled-scene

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
    hi: [8.25 mm, 0.65 mm, 39.6 mm]
    frequency: 55 Hz
    gamma: 11
    phase: 3.141592653589793
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    tangential_stiffness: 6.425 N/m
    restitution: 0.97
    tangential_restitution: 0.33
    friction: 0.1
    skin: 20 um
  integrator: {type: symplectic_euler}
  gas:            # (removed for the run without gas)
    type: compressible_gas
    every: 12
    lo: [0, 0, -1.32 mm]
    hi: [8.25 mm, 0.65 mm, 40.92 mm]
    cells: [25, 1, 128]
  drag: {type: ergun_wen_yu}   # (removed for the run without gas)
  series: {type: scalar_series, every: 1000}
