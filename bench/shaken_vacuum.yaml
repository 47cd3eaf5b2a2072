# The shaken vacuum benchmark (issue 11): the reference bed of
# scenarios/paper/vacuum_55Hz_G11.yaml (the 80 mm box, 55 Hz, Gamma = 11,
# no gas) started from the shared settled bed (bench/unpack_bed.sh), so that
# every run starts from the same particles (no settling: the overlaps of the
# file relax in the first milliseconds, as the floor starts from rest), for
# the first 0.3 s of shaking: a dense bed on the floor under a dilute
# granular gas thrown up at about 1 m/s, the case a fixed neighbour skin
# handles worst (docs/performance.md). bench/run_shaken_vacuum.sh runs it with
# fixed and adaptive skins (components.contact.skin_growth).
simulation:
  time_step: 2.08e-6 s
  end_time: 0.3 s
  seed: 2008
  output: runs/bench-shaken-vacuum
  checkpoint: {every: 100000000}

species:
  bronze: {density: 8900 kg/m^3}
  glass:  {density: 2525 kg/m^3}

components:
  bed:
    type: lammps_data
    file: ../build/bench/bed_settled.data
    species: [bronze, glass]
  gravity: {type: gravity}
  box:
    type: vibrating_box
    # The floor starts at its lowest point, z = lo + A sin(-pi/2) = 0, where
    # the shared bed rests (A = Gamma g / w^2 = 0.9036 mm); 80 mm above it.
    lo: [0, 0, 0.9036 mm]
    hi: [8.25 mm, 0.65 mm, 80.9036 mm]
    frequency: 55 Hz
    gamma: 11
    phase: -1.5707963267948966   # at the lowest point, at rest
  contact:
    type: linear_spring_dashpot
    stiffness: 20 N/m
    restitution: 0.97
    tangential_restitution: 0.33
    friction: 0.1
    skin: 20 um
  integrator: {type: symplectic_euler}
  watchdog: {type: watchdog, max_overlap_fraction: 0.6}   # as base.yaml
  segregation: {type: segregation, every: 4808}           # 0.01 s
  series: {type: scalar_series, every: 4808}
