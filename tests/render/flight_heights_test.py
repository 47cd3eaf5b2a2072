#!/usr/bin/python3
"""tools/flight_heights.py on a run made here whose tops are known: three
particles at rest without gravity, tops at 11, 21 and 31 mm. Usage:
flight_heights_test.py GRANFLOW_EXE FLIGHT_HEIGHTS_PY"""
import os
import subprocess
import sys
import tempfile

from checks import check, finish

exe, tool = sys.argv[1], sys.argv[2]


SCENE = """simulation: {{time_step: 1e-5, end_time: 1e-3, output: {out}}}
species: {{glass: {{density: 2525}}}}
components:
  box: {{type: box, lo: [0, 0, 0], hi: [2 mm, 2 mm, 40 mm]}}
  p: {{type: particle_list, particles: [
      {{species: glass, radius: 1 mm, position: [1 mm, 1 mm, 10 mm]}},
      {{species: glass, radius: 1 mm, position: [1 mm, 1 mm, 20 mm]}},
      {{species: glass, radius: 1 mm, position: [1 mm, 1 mm, 30 mm]}}]}}
  h5: {{type: hdf5, every: 10}}
  integrator: {{type: velocity_verlet}}
"""

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run")
    scene = os.path.join(tmp, "s.yaml")
    with open(scene, "w") as fh:
        fh.write(SCENE.format(out=out))
    p = subprocess.run([exe, "run", "--quiet", scene], capture_output=True, text=True)
    check(p.returncode == 0, "the run works: " + p.stderr.strip())
    p = subprocess.run([sys.executable, tool, out, "--from", "0", "--heights", "15", "25", "35", "--quiet"],
                       capture_output=True, text=True)
    print(p.stdout, p.stderr)
    check(p.returncode == 0, "the tool runs")
    check("highest particle top 31.00 mm" in p.stdout, "highest top 31 mm")
    check("above  15.0 mm:      2.00 particles on average, at most 2" in p.stdout, "two above 15 mm")
    check("above  25.0 mm:      1.00 particles on average, at most 1" in p.stdout, "one above 25 mm")
    check("above  35.0 mm:      0.00 particles on average, at most 0" in p.stdout, "none above 35 mm")
    check("over 11 snapshots" in p.stdout, "every snapshot of the run counted (t0 and 10 more)")
    p = subprocess.run([sys.executable, tool, os.path.join(tmp, "nothing")], capture_output=True, text=True)
    check(p.returncode != 0 and "no " in p.stderr and "particles.h5" in p.stderr, "a folder without a run: clear error")

finish()
