#!/usr/bin/python3
"""tools/layers.py on a run made here whose layers are known: a column of
twenty particles at rest without gravity, glass in the lower half and bronze
in the upper half. Usage: layers_test.py GRANFLOW_EXE LAYERS_PY"""
import os
import subprocess
import sys
import tempfile

from checks import check, finish

exe, tool = sys.argv[1], sys.argv[2]


def particle(species, z_mm):
    return f"{{species: {species}, radius: 0.4 mm, position: [1 mm, 1 mm, {z_mm} mm]}}"


column = [particle("glass", z) for z in range(1, 11)] + [particle("bronze", z) for z in range(11, 21)]
SCENE = """simulation: {{time_step: 1e-5, end_time: 1e-3, output: {out}}}
species: {{glass: {{density: 2525}}, bronze: {{density: 8900}}}}
components:
  box: {{type: box, lo: [0, 0, 0], hi: [2 mm, 2 mm, 22 mm]}}
  p: {{type: particle_list, particles: [{particles}]}}
  h5: {{type: hdf5, every: 10}}
  integrator: {{type: velocity_verlet}}
"""


def layers(*args):
    p = subprocess.run([sys.executable, tool, *args], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    return p


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run")
    scene = os.path.join(tmp, "s.yaml")
    with open(scene, "w") as fh:
        fh.write(SCENE.format(out=out, particles=", ".join(column)))
    p = subprocess.run([exe, "run", "--quiet", scene], capture_output=True, text=True)
    check(p.returncode == 0, "the run works: " + p.stderr.strip())
    # The bed from the 0.5th to the 99.5th percentile of the centres: 1.1 to 19.9 mm.
    p = layers(out, "--species", "bronze", "--bands", "4", "--at", "0")
    check(p.returncode == 0, "the tool runs")
    check("| 0 s | 1.1-19.9 | 0.00 0.00 1.00 1.00 |" in p.stdout, "four bands: glass below, bronze above")
    check("bronze: 0.50 of the solids volume" in p.stdout, "half the bed's volume is bronze")
    p = layers(out, "--bands", "2")
    check("glass share by band, bottom to top (2 bands)" in p.stdout, "the first species of the run by default")
    check("| 0.001 s | 1.1-19.9 | 1.00 0.00 |" in p.stdout, "the last snapshot by default, glass in the lower band")
    p = layers(out, "--species", "bronze", "--bands", "2", "--from", "0", "--to", "1")
    check("| 0-1 s (11 snapshots) | 1.1-19.9 | 0.00 1.00 |" in p.stdout, "a window: every snapshot in it, one row")
    p = layers(out, "--species", "steel")
    check(p.returncode != 0 and "no species 'steel' (it has glass, bronze)" in p.stderr, "an unknown species: clear error")
    p = layers(out, "--from", "5")
    check(p.returncode != 0 and "no snapshot in [5.0, 0.001] s" in p.stderr, "an empty window: clear error")
    p = layers(os.path.join(tmp, "nothing"))
    check(p.returncode != 0 and "no " in p.stderr and "particles.h5" in p.stderr, "a folder without a run: clear error")

finish()
