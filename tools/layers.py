#!/usr/bin/env python3
"""The layers of a bed: from a run's HDF5 snapshots, one species' share of
the solids volume in equal height bands of the bed, bottom to top. The bed
runs from the 0.5th to the 99.5th percentile of the particle centres'
heights, so that a few particles in flight do not stretch it. A layer the
segregation analysis's thirds cannot resolve (the 130 Hz sandwich of
docs/validation.md: a bronze band under a thin glass cap) shows here band
by band.

    /usr/bin/python3 tools/layers.py RUN_DIR [--at 2 4 6] [--bands 10] [--species bronze]
    /usr/bin/python3 tools/layers.py RUN_DIR --from 10 --to 15

--at: the snapshots nearest these times, a row each (default: the last
snapshot); --from/--to: one row, the mean share over the snapshots in
[from, to] (each band's species volume over its solids volume, summed over
the snapshots). Rows are a markdown table: time, the bed's extent, the
shares; the last line gives the species' share of the whole bed (what a
well-mixed bed has in every band).
"""
import argparse
import os
import sys

import h5py
import numpy as np


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def mm(z):
    s = f"{z * 1e3:.1f}"
    return "0.0" if s == "-0.0" else s


def band_volumes(g, index, bands):
    """(species volume, solids volume) per band, and the bed's extent [m], of one snapshot."""
    z = g["position"][:, 2]
    vol = g["radius"][:] ** 3  # (4/3 pi cancels in the shares)
    lo, hi = np.percentile(z, [0.5, 99.5])
    k = np.clip(((z - lo) / max(hi - lo, 1e-300) * bands).astype(int), 0, bands - 1)
    mine = g["species"][:] == index
    total = np.bincount(k, weights=vol, minlength=bands)
    own = np.bincount(k[mine], weights=vol[mine], minlength=bands)
    return own, total, lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="run folder (holding particles.h5)")
    ap.add_argument("--file", default="particles.h5", help="HDF5 file inside the run folder (default particles.h5)")
    ap.add_argument("--at", type=float, nargs="+", help="times [s]: the snapshot nearest each, a row each")
    ap.add_argument("--from", dest="t_from", type=float, help="start of a window [s] averaged into one row")
    ap.add_argument("--to", dest="t_to", type=float, help="end of that window [s] (default: the last snapshot)")
    ap.add_argument("--bands", type=int, default=10, help="equal height bands of the bed (default 10)")
    ap.add_argument("--species", help="the species whose share is given (default: the first of the run)")
    a = ap.parse_args()
    if a.bands < 1:
        sys.exit(f"layers: --bands {a.bands}: give a whole number of at least 1")
    if a.at and a.t_from is not None:
        sys.exit("layers: give --at or --from/--to, not both")
    if a.t_to is not None and a.t_from is None:
        sys.exit("layers: --to needs --from")
    path = os.path.join(a.run, a.file)
    if not os.path.isfile(path):
        sys.exit(f"layers: no {path}; give a run folder written by the hdf5 writer")
    with h5py.File(path, "r") as f:
        if "snapshots" not in f or len(f["snapshots"]) == 0:
            sys.exit(f"layers: {path} holds no snapshots")
        names = [text(s) for s in f["species/names"][()]] if "species" in f else []
        name = a.species or (names[0] if names else None)
        if name not in names:
            sys.exit(f"layers: {path} has no species '{name}' (it has {', '.join(names) or 'none'})")
        index = names.index(name)
        snaps = f["snapshots"]
        keys = sorted(snaps.keys())
        times = np.array([float(np.asarray(snaps[k].attrs["time"]).ravel()[0]) for k in keys])
        if a.t_from is not None:
            t_to = times[-1] if a.t_to is None else a.t_to
            chosen = [[k for k, t in zip(keys, times) if a.t_from <= t <= t_to]]
            if not chosen[0]:
                sys.exit(f"layers: no snapshot in [{a.t_from}, {t_to}] s (the run's are {times[0]:g} to {times[-1]:g} s)")
            labels = [f"{a.t_from:g}-{t_to:g} s ({len(chosen[0])} snapshots)"]
        else:
            nearest = [int(np.argmin(np.abs(times - t))) for t in (a.at or [times[-1]])]
            chosen = [[keys[i]] for i in nearest]
            labels = [f"{times[i]:.4g} s" for i in nearest]
        print(f"| t | bed [mm] | {name} share by band, bottom to top ({a.bands} bands) |")
        print("|---|---|---|")
        whole_own = whole_total = 0.0
        for label, group in zip(labels, chosen):
            own = np.zeros(a.bands)
            total = np.zeros(a.bands)
            extents = []
            for k in group:
                o, t, lo, hi = band_volumes(snaps[k], index, a.bands)
                own += o
                total += t
                extents.append((lo, hi))
            whole_own, whole_total = own.sum(), total.sum()
            share = np.where(total > 0, own / np.maximum(total, 1e-300), np.nan)
            lo, hi = (mm(np.mean([e[d] for e in extents])) for d in (0, 1))
            print(f"| {label} | {lo}-{hi} | " + " ".join(f"{s:.2f}" for s in share) + " |")
        print(f"{name}: {whole_own / whole_total:.2f} of the solids volume of the whole bed (the well-mixed share)")


if __name__ == "__main__":
    main()
