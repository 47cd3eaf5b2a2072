# SPEC.md §6, artificial mass splitting: each species has the mass gravity
# acts on, the mass collisions see and the mass the gas forces accelerate,
# from three densities (2525, 4100 or 8900 kg/m^3 times the volume). This
# file writes all six out at their physical values (so the run is
# air_55Hz_G11.yaml's); a study changes them one at a time, e.g. bronze's gas
# mass and its weight:
#   granflow sweep scenarios/paper/mass_splitting_55Hz_G11.yaml \
#     --vary species.bronze.density_gas=2525,4100,8900 \
#     --vary species.bronze.density_gravity=2525,4100,8900
# Gravity acts as (m_grav / m_coll) g (plugins/force/gravity/); the gas
# force is divided by m_gas (SPEC §6).
extends: air_55Hz_G11.yaml

simulation:
  output: runs/mass_splitting_55Hz_G11

species:
  bronze: {density: 8900 kg/m^3, density_gravity: 8900 kg/m^3, density_collision: 8900 kg/m^3, density_gas: 8900 kg/m^3}
  glass: {density: 2525 kg/m^3, density_gravity: 2525 kg/m^3, density_collision: 2525 kg/m^3, density_gas: 2525 kg/m^3}
