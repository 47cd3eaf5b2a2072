#!/usr/bin/env python3
"""How much drag the bed felt: from a run's HDF5 snapshots, the mean drag
factor F of its particles, F in F_d = 3 pi mu_g d F (u - v) (the closures'
form, granflow/drag_law.hpp), and the voidage the mean particle sat in.

The gas grid written with each snapshot holds the drag coefficient per cell,
B_c = sum_i w_ic 3 pi mu_g d_i F_i (the particles' shares w_ic of the cell,
summing to 1 per particle; docs/gas.md), so

    sum_c B_c / (3 pi mu_g sum_i d_i)

is the diameter-weighted mean of F over all particles (the plain mean when
they share one diameter), exact whatever the closure. The voidage is the
cells' voidage weighted by their solids fraction (1 - eps). Both are
averaged over the snapshots in [from, to]. mu_g is the file's
/grid gas_viscosity attribute (written since 2026-12-23), else the gas
component's `viscosity` in the run's scenario.resolved.yaml where the scene
set it (the paper's scenes do, in base_air.yaml), or --viscosity (Pa s).

    /usr/bin/python3 tools/drag_factor.py RUN_DIR [--from 8 --to 10] [--viscosity 1.8e-5]

Prints one line: the run, the snapshots used, F (mean and the spread over
snapshots), the voidage.
"""
import argparse
import os
import sys

import h5py
import numpy as np
import yaml


def scene_viscosity(run):
    """The gas component's viscosity [Pa s] from RUN/scenario.resolved.yaml (older files), where the scene
    gave it (the resolved scene lists what the scene set, not the plugins' defaults)."""
    path = os.path.join(run, "scenario.resolved.yaml")
    if not os.path.exists(path):
        sys.exit(f"{path}: not found, and the HDF5 file names no gas_viscosity; give --viscosity")
    with open(path) as f:
        scene = yaml.safe_load(f)
    for name, block in (scene.get("components") or {}).items():
        if isinstance(block, dict) and "viscosity" in block:
            value = str(block["viscosity"]).split()
            if len(value) > 1 and value[1:] != ["Pa", "s"]:
                sys.exit(f"{path}: component '{name}': viscosity '{block['viscosity']}' is not in Pa s; give --viscosity")
            return float(value[0])
    sys.exit(f"{path}: no component gives a viscosity (a gas left at its plugin's default does not record it "
             "there, and this HDF5 file predates /grid's gas_viscosity); give --viscosity")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=None, help="first time [s] (default: the last snapshot)")
    ap.add_argument("--to", dest="t1", type=float, default=None, help="last time [s]")
    ap.add_argument("--viscosity", type=float, default=None, help="gas viscosity [Pa s]")
    a = ap.parse_args()
    path = os.path.join(a.run, "particles.h5")
    if not os.path.exists(path):
        sys.exit(f"{path}: not found (give a run's output folder, with its HDF5 file)")
    with h5py.File(path, "r") as f:
        if "grid" not in f or "snapshots" not in f:
            sys.exit(f"{path}: no gas grid or snapshots in the file (a run without gas has no drag)")
        if a.viscosity is not None:
            mu = a.viscosity
        elif "gas_viscosity" in f["grid"].attrs:
            mu = float(f["grid"].attrs["gas_viscosity"])
        else:
            mu = scene_viscosity(a.run)
        keys = sorted(k for k in f["snapshots"] if k in f["grid"])
        times = {k: float(f["snapshots"][k].attrs["time"]) for k in keys}
        if a.t0 is None:
            chosen = keys[-1:]
        else:
            t1 = a.t1 if a.t1 is not None else float("inf")
            chosen = [k for k in keys if a.t0 - 1e-9 <= times[k] <= t1 + 1e-9]
        if not chosen:
            sys.exit(f"{path}: no snapshot with a gas grid in [{a.t0}, {a.t1}] s")
        factors, voidages = [], []
        for k in chosen:
            g = f["grid"][k]
            B = g["drag_coefficient"][()]
            eps = g["voidage"][()]
            d_sum = 2 * f["snapshots"][k]["radius"][()].sum()
            factors.append(B.sum() / (3 * np.pi * mu * d_sum))
            solid = 1 - eps
            voidages.append((eps * solid).sum() / solid.sum())
    span = f"{times[chosen[0]]:g}-{times[chosen[-1]]:g} s" if len(chosen) > 1 else f"{times[chosen[0]]:g} s"
    print(f"{a.run}: {len(chosen)} snapshots ({span}): drag factor F {np.mean(factors):.3f} "
          f"(spread over snapshots {np.std(factors):.3f}), voidage at the mean particle {np.mean(voidages):.3f}")


if __name__ == "__main__":
    main()
