#!/usr/bin/python3
"""tools/drag_factor.py on runs made here whose drag factor is known: two
particles of two sizes, each at the centre of its gas cell, at rest in
still gas without gravity (so Re = 0), with Stokes drag (F = 1 for every
particle, plugins/drag/stokes) and with Ergun / Wen-Yu (plugins/drag/
ergun_wen_yu: the big particle's cell dense enough for Ergun,
F = (150/18)(1 - eps)/eps, the small one's for Wen-Yu, F = eps^-2.65).
Usage: drag_factor_test.py GRANFLOW_EXE DRAG_FACTOR_PY"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py

from checks import check, finish

exe, tool = sys.argv[1], sys.argv[2]

# Two cells of 2 x 2 x 2 mm, a particle at the centre of each.
RADII = (0.8, 0.6)  # mm
PARTICLES = ", ".join(
    f"{{species: glass, radius: {r} mm, position: [{x} mm, 1 mm, 1 mm]}}" for r, x in zip(RADII, (1, 3)))
SCENE = """simulation: {{time_step: 1e-5, end_time: 1e-3, output: {out}}}
species: {{glass: {{density: 2525}}}}
components:
  box: {{type: box, lo: [0, 0, 0], hi: [4 mm, 2 mm, 2 mm]}}
  p: {{type: particle_list, particles: [{particles}]}}
  gas: {{type: compressible_gas, every: 1, lo: [0, 0, 0], hi: [4 mm, 2 mm, 2 mm], cells: [2, 1, 1]}}
  drag: {{type: {drag}}}
  h5: {{type: hdf5, every: 50}}
  integrator: {{type: velocity_verlet}}
"""


def run(tmp, name, drag):
    out = os.path.join(tmp, name)
    scene = os.path.join(tmp, name + ".yaml")
    with open(scene, "w") as fh:
        fh.write(SCENE.format(out=out, particles=PARTICLES, drag=drag))
    p = subprocess.run([exe, "run", "--quiet", scene], capture_output=True, text=True)
    check(p.returncode == 0, f"the {name} run works: " + p.stderr.strip())
    return out


def tool_run(*args):
    p = subprocess.run([sys.executable, tool, *args], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    return p


def factor(stdout):
    m = re.search(r"drag factor F ([0-9.]+) \(spread over snapshots ([0-9.]+)\), voidage at the mean particle ([0-9.]+)",
                  stdout)
    return (float(m.group(1)), float(m.group(2)), float(m.group(3))) if m else None


with tempfile.TemporaryDirectory() as tmp:
    stokes = run(tmp, "stokes", "stokes")
    p = tool_run(stokes, "--from", "0", "--to", "1")
    got = factor(p.stdout)
    check(p.returncode == 0 and got is not None, "the tool runs and prints the factor")
    check(got is not None and got[0] == 1.0 and got[1] == 0.0, "Stokes drag: F = 1 in every snapshot")
    check("3 snapshots (0-0.001 s)" in p.stdout, "a window: every snapshot in it")
    # Each cell's voidage from its particle's volume.
    eps = [1 - 4 / 3 * math.pi * r**3 / 8 for r in RADII]
    mean_eps = sum(e * (1 - e) for e in eps) / sum(1 - e for e in eps)
    check(got is not None and abs(got[2] - mean_eps) < 1e-3,
          f"the voidage at the mean particle: cells {eps[0]:.4f} and {eps[1]:.4f}, solids-weighted {mean_eps:.4f}")
    ergun = run(tmp, "ergun", "ergun_wen_yu")
    got = factor(tool_run(ergun).stdout)
    F = [(150 / 18) * (1 - eps[0]) / eps[0], eps[1] ** -2.65]  # eps[0] < 0.8 < eps[1]
    want = (RADII[0] * F[0] + RADII[1] * F[1]) / sum(RADII)
    check(got is not None and abs(got[0] - want) < 2e-3,
          f"Ergun / Wen-Yu at rest: F {F[0]:.4f} and {F[1]:.4f}, diameter-weighted {want:.4f}")
    # The viscosity comes from the file (the scene gives none); one given instead scales F by its ratio.
    got = factor(tool_run(stokes, "--viscosity", "3.6e-5").stdout)
    check(got is not None and abs(got[0] - 0.5) < 1e-9, "--viscosity overrides the scene's (twice mu: F halves)")
    # A file from before /grid had gas_viscosity: the viscosity from the run's
    # scenario.resolved.yaml, where the scene gave one (the resolved scene
    # lists what was set, not the plugins' defaults, and this scene sets none).
    old = os.path.join(tmp, "old")
    shutil.copytree(stokes, old)
    with h5py.File(os.path.join(old, "particles.h5"), "a") as f:
        del f["grid"].attrs["gas_viscosity"]
    p = tool_run(old)
    check(p.returncode != 0 and "no component gives a viscosity" in p.stderr and "give --viscosity" in p.stderr,
          "no viscosity in the file, none in the scene: clear error")
    resolved = os.path.join(old, "scenario.resolved.yaml")
    with open(resolved) as fh:
        text = fh.read()
    check("    type: compressible_gas\n" in text, "the resolved scene has the gas component")

    def with_viscosity(value):
        with open(resolved, "w") as fh:
            fh.write(text.replace("    type: compressible_gas\n", f"    type: compressible_gas\n    viscosity: {value}\n"))

    with_viscosity("3.6e-5 Pa s")
    got = factor(tool_run(old).stdout)
    check(got is not None and abs(got[0] - 0.5) < 1e-9, "the scene's viscosity is the one used (twice the run's: F halves)")
    with_viscosity("18 uPa s")
    p = tool_run(old)
    check(p.returncode != 0 and "is not in Pa s; give --viscosity" in p.stderr, "a viscosity in other units: clear error")
    os.remove(resolved)
    p = tool_run(old)
    check(p.returncode != 0 and "scenario.resolved.yaml: not found" in p.stderr, "neither file nor scene: clear error")
    p = tool_run(stokes, "--from", "5")
    check(p.returncode != 0 and "no snapshot with a gas grid in [5.0, None] s" in p.stderr, "an empty window: clear error")
    p = tool_run(os.path.join(tmp, "nothing"))
    check(p.returncode != 0 and "particles.h5: not found" in p.stderr, "a folder without a run: clear error")

finish()
