#!/usr/bin/python3
"""tools/cycle_report.py on a run folder written here whose answers are known
in closed form (no simulation): a box of 2 x 1 mm shaken at 50 Hz, a bed of
1,000 spheres of 0.1 mm radius whose bottom sits g(t) = 0.3 + 0.2 sin(w t)
mm above the floor and whose top stays 4 mm above its bottom, the floor
pressure at p0. Then the packing fraction is N (4/3 pi r^3) / (2 mm x 1 mm x
4 mm) = 0.524 in every phase bin; the gas flux down through the bed is dg/dt
= 0.2 mm w cos(w t), peak 62.8 mm/s; with a porous floor no flux is
estimated. (The amplitude is written in mm: the tool must read the unit.) Usage: cycle_report_test.py CYCLE_REPORT_PY"""
import math
import os
import subprocess
import sys
import tempfile

import h5py

from checks import check, finish

tool = sys.argv[1]


f, A = 50.0, 0.5e-3
w = 2 * math.pi * f
SCENE = """# resolved
components:
  box:
    type: vibrating_box
    hi: [2 mm, 1 mm, 20 mm]
    frequency: 50 Hz
    amplitude: 0.5 mm
    phase: -1.5707963267948966
{porous}"""
POROUS = """  floor:
    type: prescribed_pressure
    wall: z_lo
    pressure: 1e5 Pa
"""


def write_run(folder, porous):
    os.makedirs(folder)
    with open(os.path.join(folder, "scenario.resolved.yaml"), "w") as fh:
        fh.write(SCENE.format(porous=POROUS if porous else ""))
    with h5py.File(os.path.join(folder, "particles.h5"), "w") as h:
        h.create_dataset("snapshots/000000/radius", data=[1e-4] * 1000)
    with open(os.path.join(folder, "cycle.csv"), "w") as fh:
        fh.write("time,cycle.bed_bottom,cycle.bed_top,gas.floor_pressure,gas.lid_pressure\n")
        for k in range(4000):  # 20 cycles, 200 samples a cycle
            t = k * 1e-4
            floor = A * math.sin(w * t - math.pi / 2)
            bottom = floor + 0.3e-3 + 0.2e-3 * math.sin(w * t)
            fh.write(f"{t},{bottom},{bottom + 4e-3},1e5,1e5\n")


with tempfile.TemporaryDirectory() as tmp:
    closed, porous = os.path.join(tmp, "closed"), os.path.join(tmp, "porous")
    write_run(closed, False)
    write_run(porous, True)
    p = subprocess.run([sys.executable, tool, closed, "--from", "0"], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    check(p.returncode == 0, "the tool runs")
    check("A = 0.500 mm, f = 50 Hz" in p.stdout, "amplitude 0.5 mm read with its unit")
    check("gap under the bed: mean 0.300 mm, largest 0.500 mm" in p.stdout, "gap 0.3 +- 0.2 mm")
    phi = 1000 * 4 / 3 * math.pi * 1e-12 / (2e-3 * 1e-3 * 4e-3)
    check(f"packing fraction of the bed: {phi:.3f} to {phi:.3f}" in p.stdout, f"packing fraction {phi:.3f} in every bin")
    line = next((l for l in p.stdout.splitlines() if "gas flux down through the bed" in l), "")
    numbers = [float(x) for x in line.split(":")[-1].replace("mm/s by phase", "").split(" to ")] if line else []
    peak = 0.2e-3 * w * 1e3  # mm/s
    # 12 bins: the bin mean and the central difference lower the peak by
    # sinc(pi/12) sin(pi/6)/(pi/6) = 0.944, and the bin centres lie 15 degrees
    # off the peak (cos 15 = 0.966): 0.912 of it
    k = math.sin(math.pi / 12) / (math.pi / 12) * math.sin(math.pi / 6) / (math.pi / 6) * math.cos(math.pi / 12)
    check(len(numbers) == 2 and abs(numbers[1] / peak - k) < 0.01 and abs(numbers[0] / peak + k) < 0.01,
          f"flux peaks near +-{peak:.1f} mm/s (read {numbers})")
    p = subprocess.run([sys.executable, tool, porous, "--from", "0"], capture_output=True, text=True)
    check(p.returncode == 0 and "not estimated: the floor is porous" in p.stdout, "a porous floor: no flux estimate")

finish()
