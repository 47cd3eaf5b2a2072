# The gas of SPEC §3-§4 for the reference box, to `include:` in a paper scene
# (air_55Hz_G11.yaml, air_130Hz_G10.yaml; like base.yaml it is not a scene of its own): air at 1 bar and 20 C on a 2D
# (x, z) grid, one cell across the 0.65 mm depth (the pseudo-2D box, SPEC §3),
# and the paper's drag closure (Ergun / Wen-Yu, SPEC §4).
#
# Grid: 0.33 mm cells (3 mean particle diameters, SPEC §8), 25 across the
# 8.25 mm width; in z from -1.32 mm to 40.92 mm (128 cells), which covers a
# 39.6 mm box over a travel of up to 1.32 mm either way (55 Hz / Gamma 11:
# A = 0.90 mm; 130 Hz / Gamma 10: 0.147 mm). A scene with another box height
# sets gas.hi and gas.cells to match.
components:
  gas:
    type: compressible_gas
    every: 12                     # gas step 2.5e-5 s = 12 particle steps of 2.08e-6 s (SPEC §3)
    dimensions: 2
    lo: [0, 0, -1.32 mm]
    hi: [8.25 mm, 0.65 mm, 40.92 mm]
    cells: [25, 1, 128]
    viscosity: 1.8e-5 Pa s
    pressure: 1e5 Pa
    density: 1.2 kg/m^3
  drag: {type: ergun_wen_yu}
