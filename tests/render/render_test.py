#!/usr/bin/python3
"""tools/render.py on small runs made here: the snapshot PNG has the size
asked for and shows both species' colours, the gas arrows are drawn when a
field is there, the mixing plot (of one run or two) and the phase diagram
are written, and bad input gives one clear error. Usage: render_test.py GRANFLOW_EXE RENDER_PY"""
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import matplotlib.image as mpimg
import numpy as np

from checks import check, finish

exe, render = sys.argv[1], sys.argv[2]


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0 and not kw.get("check_fail"):
        print(" ".join(cmd), "\n", p.stdout, p.stderr)
    return p


SCENE = """simulation: {{time_step: 1e-5, end_time: 2e-4, output: {out}}}
species: {{glass: {{density: 2525}}, bronze: {{density: 8900}}}}
components:
  box: {{type: vibrating_box, lo: [0, 0, 0], hi: [2 mm, 0.65 mm, 4 mm], frequency: {f}, {shake}}}
  fill: {{type: random_mixed, arrangement: layered, region_min: [0.06 mm, 0.06 mm, 0.06 mm],
         region_max: [1.94 mm, 0.59 mm, 2.5 mm],
         groups: [{{species: glass, count: 300, radius: 55 um}}, {{species: bronze, count: 100, radius: 55 um}}]}}
  seg: {{type: segregation, every: 5, bins: 8}}
  h5: {{type: hdf5, every: 10, snapshot_every: 1}}
  csv: {{type: scalar_series, every: 5}}
  integrator: {{type: velocity_verlet}}
"""


def hex_rgb(h):
    return np.array([int(h[i:i + 2], 16) / 255 for i in (1, 3, 5)])


def pixels_near(img, colour, tol=0.04):
    return int(np.sum(np.all(np.abs(img[:, :, :3] - hex_rgb(colour)) < tol, axis=2)))


with tempfile.TemporaryDirectory() as tmp:
    runs = []
    for name, f, shake in [("low", "55 Hz", "gamma: 11"), ("high", "130 Hz", "amplitude: 0.147 mm")]:
        scene = os.path.join(tmp, name + ".yaml")
        out = os.path.join(tmp, name)
        with open(scene, "w") as fh:
            fh.write(SCENE.format(out=out, f=f, shake=shake))
        p = run([exe, "run", "--quiet", scene])
        check(p.returncode == 0, f"granflow runs the {name} scene")
        check("segregation (seg): bronze at the top" in p.stdout, "summary line on stdout with --quiet: " + p.stdout.strip().splitlines()[0] if p.stdout else "no stdout")
        runs.append(out)
    run_dir = runs[0]

    p = run(["/usr/bin/python3", render, "snapshots", run_dir, "--last", "--dpi", "100"])
    check(p.returncode == 0, "render.py snapshots")
    png = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ""
    check(png.startswith(os.path.join(run_dir, "pictures")) and os.path.isfile(png), f"prints where the PNG went: {png}")
    if os.path.isfile(png):
        img = mpimg.imread(png)
        check(img.shape[1] == 600 and 250 <= img.shape[0] <= 1200, f"PNG is 6 in x 100 dpi wide: {img.shape}")
        bronze, glass = pixels_near(img, "#c07a2c"), pixels_near(img, "#6fa8dc")
        check(bronze > 500, f"bronze's colour appears ({bronze} pixels)")
        check(glass > 1500, f"glass's colour appears ({glass} pixels)")
        check(glass > bronze, "three times as much glass as bronze shows more glass")

    # --zrange: a frame of the lower 1 mm holds glass only (the layered bed has bronze above it).
    p = run(["/usr/bin/python3", render, "snapshots", run_dir, "--last", "--dpi", "100", "--zrange", "0", "1",
             "--out", os.path.join(tmp, "zr")])
    check(p.returncode == 0, "render.py snapshots --zrange")
    if p.returncode == 0:
        img = mpimg.imread(p.stdout.strip().splitlines()[-1])
        bronze, glass = pixels_near(img, "#c07a2c"), pixels_near(img, "#6fa8dc")
        check(glass > 500 and bronze < 150, f"the lower 1 mm shows glass, no bronze but its legend marker ({glass} and {bronze} pixels)")
    p = run(["/usr/bin/python3", render, "snapshots", run_dir, "--last", "--zrange", "2", "1"])
    check(p.returncode == 1 and "--zrange 2 1" in p.stderr, "an upside-down --zrange: a clear error: " + p.stderr.strip())

    # A gas field: arrows per cell (black pixels), no error.
    gas = os.path.join(tmp, "gas")
    shutil.copytree(run_dir, gas)
    with h5py.File(os.path.join(gas, "particles.h5"), "a") as f:
        g = f.create_group("grid")
        g.attrs["origin"] = [0.0, 0.0, 0.0]
        g.attrs["spacing"] = [0.5e-3, 0.65e-3, 0.5e-3]
        g.attrs["cells"] = [4, 1, 8]
        last = sorted(f["snapshots"].keys())[-1]
        drag = np.zeros((8, 1, 4, 3))
        drag[..., 2] = 1.0
        g.create_group(last).create_dataset("drag", data=drag)
    p = run(["/usr/bin/python3", render, "snapshots", gas, "--last", "--dpi", "100"])
    check(p.returncode == 0, "snapshots with a drag field")
    if p.returncode == 0:
        img = mpimg.imread(p.stdout.strip().splitlines()[-1])
        check(pixels_near(img, "#000000", 0.1) > 200, "drag arrows drawn")
    p = run(["/usr/bin/python3", render, "snapshots", run_dir, "--last", "--vectors", "drag", "--out", os.path.join(tmp, "pv")])
    check(p.returncode == 0 and "no gas field 'drag'" in p.stderr, "asked-for field absent: particles only, said on stderr")

    p = run(["/usr/bin/python3", render, "mixing", run_dir])
    check(p.returncode == 0 and p.stdout.strip().endswith("pictures/mixing.png"), "render.py mixing: " + p.stdout.strip())
    check("5 samples from " + os.path.join(run_dir, "series.csv") in p.stderr,
          "mixing from series.csv, which has more rows than the HDF5 file: " + p.stderr.strip())
    if p.returncode == 0:
        check(mpimg.imread(p.stdout.strip()).shape[1] == 840, "mixing plot is 7 in x 120 dpi wide")

    # A folder kept by `granflow sweep --keep` (series.csv, no particles.h5):
    # the same picture, pixel for pixel, from the CSV alone.
    kept = os.path.join(tmp, "kept", os.path.basename(run_dir))  # the same name: the title shows it
    os.makedirs(kept)
    shutil.copy(os.path.join(run_dir, "series.csv"), kept)
    q = run(["/usr/bin/python3", render, "mixing", kept])
    check(q.returncode == 0 and "5 samples from " + os.path.join(kept, "series.csv") in q.stderr,
          "mixing of a kept folder, from series.csv alone: " + q.stderr.strip())
    if p.returncode == 0 and q.returncode == 0:
        check(np.array_equal(mpimg.imread(p.stdout.strip()), mpimg.imread(q.stdout.strip())),
              "the kept folder's picture is the full folder's")

    # A sweep point's folder name runs to 150 characters: the title is broken
    # into lines that fit the 7-inch picture, and loses nothing.
    spec = importlib.util.spec_from_file_location("render", render)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    title = "0_time_step=1.04e-6s" + "_every=4808" * 12 + "_end_time=10: segregation (cycle)"
    lines = module.wrapped(title).split("\n")
    check("".join(lines) == title and len(lines) == 3 and max(map(len, lines)) <= 70,
          "a long title in lines of at most 70 characters: " + repr(lines))

    # Two runs in one picture: a line per run (the first black, the second red) in both panels.
    p = run(["/usr/bin/python3", render, "mixing", *runs, "--out", os.path.join(tmp, "cmp")])
    check(p.returncode == 0 and p.stdout.strip().endswith("cmp/mixing_compare.png"), "render.py mixing of two runs: " + p.stdout.strip())
    check(p.stderr.count("samples of seg from") == 2, "each run's series read: " + p.stderr.strip())
    if p.returncode == 0:
        img = mpimg.imread(p.stdout.strip())
        black, red = pixels_near(img, "#000000", 0.1), pixels_near(img, "#e06666", 0.12)
        check(black > 300 and red > 300, f"both runs' lines drawn ({black} black and {red} red pixels)")
    p = run(["/usr/bin/python3", render, "mixing", run_dir, os.path.join(tmp, "nothing")])
    check(p.returncode == 1 and "nothing" in p.stderr, "a missing second run: a clear error: " + p.stderr.strip())

    phase = os.path.join(tmp, "phase.png")
    p = run(["/usr/bin/python3", render, "phase", *runs, "--out", phase])
    check(p.returncode == 0 and os.path.isfile(phase), "render.py phase")
    check("f = 55 Hz, Gamma = 11: top" in p.stdout, "Gamma and f from the scene, outcome from the summary: " + p.stdout)
    check("f = 130 Hz, Gamma = 10" in p.stdout, "Gamma from the amplitude: A (2 pi f)^2 / g = 10.0")

    # A study's table (as granflow study writes it, its Pareto column for
    # mixing_rms): drawn for another error column, the front is that
    # column's: every=24 (cheapest) and every=6 (closest); every=12 is
    # beaten by every=24 on both (and study.csv's own column says otherwise).
    sdir = os.path.join(tmp, "study")
    os.makedirs(sdir)
    with open(os.path.join(sdir, "study.csv"), "w") as fh:
        fh.write("point,components.gas.every,status,wall_s,particle_steps_per_s,max_overlap,energy_rms,mixing_rms,"
                 "height_rms_bronze,probe_e,probe_e_error,outcome,same_outcome,pareto\n"
                 "0_every=6,\"6\",done,300,1e7,0.18,0,0,0,0.97,0,mixed,yes,yes\n"
                 "1_every=12,\"12\",done,280,1e7,0.15,0.02,0.0001,0.005,0.97,0,mixed,yes,yes\n"
                 "2_every=24,\"24\",done,270,1e7,0.17,0.02,0.0006,0.002,0.97,0,mixed,no,no\n")
    p = run(["/usr/bin/python3", render, "study", sdir, "--error", "height_rms_bronze"])
    check(p.returncode == 0 and os.path.isfile(os.path.join(sdir, "study.png")), "render.py study")
    check("Pareto front of height_rms_bronze against wall time: every=24; every=6" in p.stderr,
          "the front is the drawn column's: " + p.stderr.strip())

    p = run(["/usr/bin/python3", render, "snapshots", os.path.join(tmp, "nothing")])
    check(p.returncode == 1 and p.stderr.startswith("render.py: error: ") and p.stderr.count("\n") == 1,
          "a missing run folder: one error line: " + p.stderr.strip())

finish()
