#!/usr/bin/env python3
"""The bed through a shaking cycle, from a run's cycle.csv (a `segregation`
instance named `cycle` and a `scalar_series` writing cycle.csv, as in
scenarios/paper/air_55Hz_G11.yaml).

Per phase bin of the box's motion z = A sin(w t + phase), averaged over the
cycles from --from seconds on: the gap under the bed (its bottom, the 1%
quantile of the particle bottoms, above the floor), the bed's top above the
floor, and (with gas) the pressure in the open cells at the floor and under
the lid, relative to p0. Also, per phase bin:
- the bed's mean packing fraction, the particles' volume (from the first
  snapshot in particles.h5) over the box's cross-section times the bed's
  height (top minus bottom);
- with gas and a closed floor, the gas flux down through the bottom of the
  bed, as a superficial velocity relative to the floor: the gas under the
  bed can only have come through it, so by mass conservation (isothermal
  gas, rho proportional to p) q = d/dt (gap * p_floor / p0), taken by
  central differences of the phase-binned means. It is an estimate: the
  gap is an effective thickness (the bed's bottom is the 1% quantile of the
  particle bottoms) and the pressure is the mean over the floor cells.
Prints a table and, with --png, draws one picture with every run given.

    /usr/bin/python3 tools/cycle_report.py RUN [RUN ...] [--from 0.5] [--bins 12] [--png out.png]
"""
import argparse
import csv
import math
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render import Failure, si  # noqa: E402  (a scene value with its unit, in SI)


def resolved_scene(run):
    text = open(os.path.join(run, "scenario.resolved.yaml")).read()
    return yaml.safe_load("\n".join(l for l in text.splitlines() if not l.startswith("#")))


def box_section_and_floor(scene):
    """The box's cross-section (x times y) [m^2], and whether its floor is closed
    (no component prescribes the gas pressure at z_lo)."""
    section, closed = None, True
    for c in scene["components"].values():
        if c.get("type") == "vibrating_box":
            lo = [si(v, "box.lo") for v in c.get("lo", [0, 0, 0])]
            hi = [si(v, "box.hi") for v in c["hi"]]
            section = (hi[0] - lo[0]) * (hi[1] - lo[1])
        if c.get("type") == "prescribed_pressure" and c.get("wall") == "z_lo":
            closed = False
    return section, closed


def particle_volume(run):
    """The particles' total volume [m^3] from the first snapshot of particles.h5."""
    import h5py
    with h5py.File(os.path.join(run, "particles.h5"), "r") as f:
        first = sorted(f["snapshots"].keys())[0]
        r = f["snapshots"][first]["radius"][:]
    return float(sum(4.0 / 3.0 * math.pi * x**3 for x in r))


def box_motion(scene, run):
    """(A, w, phase) of the vibrating box from the run's resolved scene."""
    for c in scene["components"].values():
        if c.get("type") == "vibrating_box":
            w = 2 * math.pi * si(c["frequency"], "box.frequency")
            g = si(c.get("g", 9.81), "box.g")
            A = si(c["amplitude"], "box.amplitude") if "amplitude" in c else si(c["gamma"], "box.gamma") * g / w**2
            return A, w, si(c.get("phase", 0), "box.phase")
    raise SystemExit(f"{run}: no vibrating_box in the scene")


def report(run, start, bins):
    scene = resolved_scene(run)
    A, w, phase = box_motion(scene, run)
    rows = list(csv.DictReader(open(os.path.join(run, "cycle.csv"))))
    key = lambda name: next((k for k in rows[0] if k == "cycle." + name), None)
    kb, kt = key("bed_bottom"), key("bed_top")
    if not kb:
        raise SystemExit(f"{run}: cycle.csv has no cycle.bed_bottom (a `segregation` instance named `cycle`)")
    gas = "gas.floor_pressure" in rows[0]
    section, closed_floor = box_section_and_floor(scene)
    volume = particle_volume(run)
    acc = [[0.0] * 6 for _ in range(bins)]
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
        a[5] += volume / (section * (float(r[kt]) - float(r[kb])))
        if gas:
            a[3] += float(r["gas.floor_pressure"]) - 1e5
            a[4] += float(r["gas.lid_pressure"]) - 1e5
    print(f"{run}: A = {A * 1e3:.3f} mm, f = {w / 2 / math.pi:.0f} Hz, from t = {start} s, {len(gaps)} samples")
    print(f"  gap under the bed: mean {1e3 * sum(gaps) / len(gaps):.3f} mm, largest {1e3 * max(gaps):.3f} mm; "
          f"bed top above the floor: mean {1e3 * sum(tops) / len(tops):.2f} mm, largest {1e3 * max(tops):.2f} mm")
    if mixing:
        print(f"  Lacey index over the window: {min(mixing):.3f} to {max(mixing):.3f}")
    flux = gas and closed_floor and all(a[0] for a in acc)
    # q = d/dt (gap p / p0) over the phase bins, periodic: positive when gas
    # flows down through the bed into the gap
    period = 2 * math.pi / w
    held = [a[1] / a[0] * (1 + a[3] / a[0] / 1e5) for a in acc] if flux else []
    q = [(held[(b + 1) % bins] - held[b - 1]) / (2 * period / bins) for b in range(bins)] if flux else []
    fractions = [a[5] / a[0] for a in acc if a[0]]
    print(f"  packing fraction of the bed: {min(fractions):.3f} to {max(fractions):.3f} by phase")
    if flux:
        print(f"  gas flux down through the bed (superficial, relative to the floor): "
              f"{1e3 * min(q):.1f} to {1e3 * max(q):.1f} mm/s by phase")
    elif gas:
        print("  (gas flux through the bed not estimated: " +
              ("the floor is porous)" if not closed_floor else "a phase bin has no sample)"))
    print("  phase (0: floor lowest)  gap [mm]  top [mm]  packing" +
          ("  floor p - p0 [Pa]  lid p - p0 [Pa]" if gas else "") + ("  flux down [mm/s]" if flux else ""))
    table = []
    for b, a in enumerate(acc):
        if not a[0]:
            continue
        line = [(b + 0.5) / bins, a[1] / a[0] * 1e3, a[2] / a[0] * 1e3, a[5] / a[0]]
        line += [a[3] / a[0], a[4] / a[0]] if gas else []
        line += [1e3 * q[b]] if flux else []
        table.append(line)
        print("  " + f"{line[0]:.3f}".rjust(22) + f"{line[1]:10.3f}{line[2]:10.2f}{line[3]:9.3f}" +
              (f"{line[4]:19.1f}{line[5]:17.1f}" if gas else "") + (f"{line[6]:18.1f}" if flux else ""))
    return table, gas


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="start", type=float, default=0.2, help="first time [s] averaged (default 0.2)")
    ap.add_argument("--bins", type=int, default=12)
    ap.add_argument("--png", help="draw the gap, the top and the floor pressure against the phase")
    a = ap.parse_args()
    try:
        tables = [(run, *report(run, a.start, a.bins)) for run in a.runs]
    except Failure as e:  # a scene value without a unit render.si knows
        raise SystemExit(f"cycle_report: {e}")
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(4, 1, figsize=(6, 10), sharex=True)
        for run, t, gas in tables:
            name = os.path.basename(os.path.normpath(run))
            ph = [r[0] for r in t]
            ax[0].plot(ph, [r[1] for r in t], "o-", label=name)
            ax[1].plot(ph, [r[2] for r in t], "o-", label=name)
            ax[2].plot(ph, [r[3] for r in t], "o-", label=name)
            if gas:
                ax[3].plot(ph, [r[4] for r in t], "o-", label=name + " (floor)")
        ax[0].set_ylabel("gap under the bed [mm]")
        ax[1].set_ylabel("bed top above floor [mm]")
        ax[2].set_ylabel("packing fraction of the bed")
        ax[3].set_ylabel("floor pressure - p0 [Pa]")
        ax[3].set_xlabel("phase of the cycle (0: floor at its lowest)")
        for x in ax:
            x.legend(fontsize=8)
            x.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.png, dpi=100)
        print(a.png, file=sys.stderr)


if __name__ == "__main__":
    main()
