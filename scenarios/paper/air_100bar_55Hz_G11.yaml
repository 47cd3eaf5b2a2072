# SPEC.md §6: the gas at 100 bar instead of 1, at 55 Hz, Gamma = 11 (the
# shaking SPEC does not give; bronze-on-top shaking, where the gas matters
# most). Isothermal ideal gas: the density rises with the pressure (1.2 x 100
# = 120 kg/m^3) and the sound speed sqrt(p / rho) stays 289 m/s; the
# viscosity of air barely depends on pressure and is kept (1.8e-5 Pa s).
extends: air_55Hz_G11.yaml

simulation:
  output: runs/air_100bar_55Hz_G11

components:
  gas:
    pressure: 100 bar
    density: 120 kg/m^3
