# granflow 0.1.0 (build 53e15c301007), seed 2008, started 2026-12-24T21:18:41Z
# plugins: random_mixed 1.0.0; gravity 1.0.0; vibrating_box 1.0.0; linear_spring_dashpot 1.0.0; symplectic_euler 1.0.0; watchdog 1.0.0; segregation 1.0.0; wall_contacts 1.0.0; scalar_series 1.0.0; hdf5 1.0.0; compressible_gas 1.0.0; ergun_wen_yu 1.0.0;
simulation:
  time_step: 2.08e-6 s
  end_time: 15 s
  seed: 2008
  settle:
    max_time: 1 s
    speed: 5 mm/s
  output: runs/scan_G9_half
  checkpoint:
    every: 48077
    keep: 2
    wall_interval: 900
species:
  bronze:
    density: 8900 kg/m^3
  glass:
    density: 2525 kg/m^3
components:
  bed:
    type: random_mixed
    arrangement: mixed
    attempts: 20000
    region_min:
      - 0
      - 0
      - 0
    region_max:
      - 4.125 mm
      - 0.65 mm
      - 19.9 mm
    groups:
      - species: bronze
        count: 3750
        radius: 55 um
        sigma: 7.5 um
        clip: 3
      - species: glass
        count: 11250
        radius: 55 um
        sigma: 7.5 um
        clip: 3
  gravity:
    type: gravity
  box:
    type: vibrating_box
    hi:
      - 4.125 mm
      - 0.65 mm
      - 39.6 mm
    frequency: 200
    gamma: 9
    phase: -1.5707963267948966
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    restitution: 0.97
    tangential_restitution: 0.33
    friction: 0.1
    skin: 20 um
  integrator:
    type: symplectic_euler
  watchdog:
    type: watchdog
    max_overlap_fraction: 0.6
  segregation:
    type: segregation
    every: 2404
  walls:
    type: wall_contacts
    every: 10
    walls:
      - z_hi
      - z_lo
  series:
    type: scalar_series
    every: 2404
  snapshots:
    type: hdf5
    every: 24038
  gas:
    type: compressible_gas
    every: 12
    dimensions: 2
    lo:
      - 0
      - 0
      - -3.96 mm
    hi:
      - 4.125 mm
      - 0.65 mm
      - 43.56 mm
    cells:
      - 12
      - 1
      - 144
    viscosity: 1.8e-5 Pa s
    pressure: 1e5 Pa
    density: 1.2 kg/m^3
  drag:
    type: ergun_wen_yu
  cycle:
    type: segregation
    every: 240
  cycle_series:
    type: scalar_series
    every: 240
    file: cycle.csv
