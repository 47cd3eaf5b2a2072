# The accuracy study's scene (issue 15 item 2, docs/accuracy.md): the
# reference bed with gas, as bench/coupled_scene.yaml (the shared settled bed
# of 30,000 particles, SPEC §2 contacts, the air scene's 39.6 mm box and
# 25 x 128 gas grid, gas step 12 particle steps = 2.5e-5 s, Ergun/Wen-Yu,
# symplectic Euler), shaken at 55 Hz, Gamma = 11 for 0.1 s (5.5 cycles) from
# rest at the box's lowest point. The bed was settled at k_n = 20 N/m; a
# stiffer spring finds it overlapping too much and the bed springs up, so
# every point settles again in the still box first (a bed already at rest
# passes the first check, 5 ms later). Needs the bed unpacked:
#   bash bench/unpack_bed.sh
# then, for example (each --vary lists the most accurate setting first):
#   build/bin/granflow study bench/accuracy_reference_bed.yaml \
#     --vary components.gas.every=6,12,24 --jobs 1 --threads 1
# A stiffness moves with its step and every rate counted in steps (gas 2.5e-5 s,
# series and classification about 0.001 s), as linked keys:
#   --vary 'components.contact.stiffness,simulation.time_step,components.gas.every,components.series.every,components.segregation.every=2000 N/m:2.08e-7 s:120:4808:4808,200 N/m:6.58e-7 s:38:1520:1520,20 N/m:2.08e-6 s:12:480:480'
simulation:
  time_step: 2.08e-6 s
  end_time: 0.1 s
  seed: 1
  output: runs/accuracy-reference-bed
  settle: {max_time: 0.3 s, speed: 1 mm/s}
  checkpoint: {wall_interval: 600, keep: 1}   # a long point resumes when the study is run again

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
    hi: [8.25 mm, 0.65 mm, 39.6 mm]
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
  gas:
    type: compressible_gas
    every: 12
    dimensions: 2
    lo: [0, 0, -1.32 mm]
    hi: [8.25 mm, 0.65 mm, 40.92 mm]
    cells: [25, 1, 128]
    viscosity: 1.8e-5 Pa s
    pressure: 1e5 Pa
    density: 1.2 kg/m^3
  drag: {type: ergun_wen_yu}
  watchdog: {type: watchdog, max_overlap_fraction: 0.6}   # as base.yaml
  segregation: {type: segregation, every: 480}            # about 0.001 s
  series: {type: scalar_series, every: 480}
