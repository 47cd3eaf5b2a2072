#!/usr/bin/env python3
"""How high a shaken bed flies: from a run's HDF5 snapshots, the particle
tops z + r per snapshot (median, 99% and 99.9% quantiles, highest) and, over
the snapshots from --from on, the time-averaged number of particles above
each of --heights. Used for the box height of scenarios/paper/base.yaml
(docs/validation.md).

    /usr/bin/python3 tools/flight_heights.py RUN_DIR [--from 0.1] [--heights 20 30 40 50 60]
"""
import argparse
import os
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="run folder (holding particles.h5)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.1, help="start of the averaging window [s]")
    ap.add_argument("--heights", type=float, nargs="+", default=[20, 30, 40, 50, 60], help="heights [mm]")
    ap.add_argument("--quiet", action="store_true", help="only the summary, not a line per snapshot")
    a = ap.parse_args()
    path = os.path.join(a.run, "particles.h5")
    if not os.path.exists(path):
        sys.exit(f"flight_heights: no {path}; give a run folder written by the hdf5 writer")
    with h5py.File(path, "r") as f:
        if "snapshots" not in f or len(f["snapshots"]) == 0:
            sys.exit(f"flight_heights: {path} holds no snapshots")
        snaps = f["snapshots"]
        counts = {h: [] for h in a.heights}
        highest = 0.0
        for key in sorted(snaps.keys()):
            g = snaps[key]
            t = float(g.attrs["time"])
            top = (g["position"][:, 2] + g["radius"][:]) * 1e3  # mm
            q50, q99, q999 = np.quantile(top, [0.5, 0.99, 0.999])
            if not a.quiet:
                print(f"t = {t:7.4f} s  tops [mm]: median {q50:6.2f}  99% {q99:6.2f}  99.9% {q999:6.2f}  highest {top.max():6.2f}")
            if t >= a.t_from:
                highest = max(highest, top.max())
                for h in a.heights:
                    counts[h].append(np.count_nonzero(top > h))
    n = len(counts[a.heights[0]])
    if n == 0:
        sys.exit(f"flight_heights: no snapshot at or after t = {a.t_from} s")
    print(f"over {n} snapshots from t = {a.t_from} s: highest particle top {highest:.2f} mm")
    for h in a.heights:
        c = np.array(counts[h])
        print(f"  above {h:5.1f} mm: {c.mean():9.2f} particles on average, at most {c.max()}")


if __name__ == "__main__":
    main()
