# expect: lattice_overfull.yaml:8:12: parameter 'count' of component 'cloud' \(lattice\): 1000000 particles of radius .* do not fit
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  cloud:
    type: lattice
    species: glass
    count: 1000000
    radius: 55 um
    region_min: [0, 0, 0]
    region_max: [1 mm, 1 mm, 1 mm]
  integrator: {type: symplectic_euler}
