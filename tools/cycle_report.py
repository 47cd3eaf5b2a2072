#!/usr/bin/env python3
"""The bed through a shaking cycle, from a run's cycle.csv (a `segregation`
instance named `cycle` and a `scalar_series` writing cycle.csv, as in
scenarios/paper/air_55Hz_G11.yaml).

Per phase bin of the box's motion z = A sin(w t + phase), averaged over the
cycles from --from seconds on: the gap under the bed (its bottom, the 1%
quantile of the particle bottoms, above the floor), the bed's top above the
floor, and (with gas) the pressure in the open cells at the floor and under
the lid, relative to p0. Prints a table and, with --png, draws one picture
with every run given.

    /usr/bin/python3 tools/cycle_report.py RUN [RUN ...] [--from 0.5] [--bins 12] [--png out.png]
"""
import argparse
import csv
import math
import os
import sys

import yaml


def box_motion(run):
    """(A, w, phase) of the vibrating box from the run's resolved scene."""
    text = open(os.path.join(run, "scenario.resolved.yaml")).read()
    scene = yaml.safe_load("\n".join(l for l in text.splitlines() if not l.startswith("#")))
    for c in scene["components"].values():
        if c.get("type") == "vibrating_box":
            f = float(str(c["frequency"]).split()[0])
            w = 2 * math.pi * f
            g = float(str(c.get("g", 9.81)).split()[0])
            A = float(str(c["amplitude"]).split()[0]) if "amplitude" in c else float(c["gamma"]) * g / w**2
            return A, w, float(str(c.get("phase", 0)).split()[0])
    raise SystemExit(f"{run}: no vibrating_box in the scene")


def report(run, start, bins):
    A, w, phase = box_motion(run)
    rows = list(csv.DictReader(open(os.path.join(run, "cycle.csv"))))
    key = lambda name: next((k for k in rows[0] if k == "cycle." + name), None)
    kb, kt = key("bed_bottom"), key("bed_top")
    if not kb:
        raise SystemExit(f"{run}: cycle.csv has no cycle.bed_bottom (a `segregation` instance named `cycle`)")
    gas = "gas.floor_pressure" in rows[0]
    acc = [[0.0] * 5 for _ in range(bins)]
    gaps, tops, mixing = [], [], []
    for r in rows:
        t = float(r["time"])
        if t < start or r[kb] in ("", "nan"):
            continue
        floor = A * math.sin(w * t + phase)
        ph = ((w * t + phase + math.pi / 2) / (2 * math.pi)) % 1.0  # 0 at the lowest point of the floor
        b = min(int(ph * bins), bins - 1)
        gap, top = float(r[kb]) - floor, float(r[kt]) - floor
        gaps.append(gap)
        tops.append(top)
        if r.get("segregation.mixing_index", "nan") != "nan":
            mixing.append(float(r["segregation.mixing_index"]))
        a = acc[b]
        a[0] += 1
        a[1] += gap
        a[2] += top
        if gas:
            a[3] += float(r["gas.floor_pressure"]) - 1e5
            a[4] += float(r["gas.lid_pressure"]) - 1e5
    print(f"{run}: A = {A * 1e3:.3f} mm, f = {w / 2 / math.pi:.0f} Hz, from t = {start} s, {len(gaps)} samples")
    print(f"  gap under the bed: mean {1e3 * sum(gaps) / len(gaps):.3f} mm, largest {1e3 * max(gaps):.3f} mm; "
          f"bed top above the floor: mean {1e3 * sum(tops) / len(tops):.2f} mm, largest {1e3 * max(tops):.2f} mm")
    if mixing:
        print(f"  Lacey index over the window: {min(mixing):.3f} to {max(mixing):.3f}")
    print("  phase (0: floor lowest)  gap [mm]  top [mm]" + ("  floor p - p0 [Pa]  lid p - p0 [Pa]" if gas else ""))
    table = []
    for b, a in enumerate(acc):
        if not a[0]:
            continue
        line = [(b + 0.5) / bins, a[1] / a[0] * 1e3, a[2] / a[0] * 1e3] + ([a[3] / a[0], a[4] / a[0]] if gas else [])
        table.append(line)
        print("  " + f"{line[0]:.3f}".rjust(22) + f"{line[1]:10.3f}{line[2]:10.2f}" +
              (f"{line[3]:19.1f}{line[4]:17.1f}" if gas else ""))
    return table, gas


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="start", type=float, default=0.2, help="first time [s] averaged (default 0.2)")
    ap.add_argument("--bins", type=int, default=12)
    ap.add_argument("--png", help="draw the gap, the top and the floor pressure against the phase")
    a = ap.parse_args()
    tables = [(run, *report(run, a.start, a.bins)) for run in a.runs]
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, figsize=(6, 8), sharex=True)
        for run, t, gas in tables:
            name = os.path.basename(os.path.normpath(run))
            ph = [r[0] for r in t]
            ax[0].plot(ph, [r[1] for r in t], "o-", label=name)
            ax[1].plot(ph, [r[2] for r in t], "o-", label=name)
            if gas:
                ax[2].plot(ph, [r[3] for r in t], "o-", label=name + " (floor)")
        ax[0].set_ylabel("gap under the bed [mm]")
        ax[1].set_ylabel("bed top above floor [mm]")
        ax[2].set_ylabel("floor pressure - p0 [Pa]")
        ax[2].set_xlabel("phase of the cycle (0: floor at its lowest)")
        for x in ax:
            x.legend(fontsize=8)
            x.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.png, dpi=100)
        print(a.png, file=sys.stderr)


if __name__ == "__main__":
    main()
