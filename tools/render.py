#!/usr/bin/python3
"""Pictures of granflow runs, drawn from a run's HDF5 output (particles.h5).

    render.py snapshots RUN_DIR [--file particles.h5] [--last | --index K ...] [--vectors FIELD]
                        [--zrange ZMIN ZMAX]
        one PNG per snapshot, like a paper figure: particles as discs of their
        true size in the x-z plane (seen from -y, the front drawn last),
        coloured by species with a legend, the time in the title; with gas
        fields in the file, the field FIELD (default: `drag`, 3 components
        per cell) as one arrow per (x, z) cell, averaged over y. No such field:
        particles only (said on stderr only when FIELD was asked for).
        The frame holds every particle of the snapshots drawn, or the
        heights --zrange gives (mm; the title counts those outside).
    render.py mixing RUN_DIR [RUN_DIR ...]
        the segregation analysis's series: the Lacey mixing index and each
        species' mean height relative to the bed over time, the time the
        final state was reached marked. From the HDF5 file's series, or from
        RUN_DIR/series.csv when that has more rows (the source is written
        on the plot). With several RUN_DIRs (e.g. one scene at two sizes):
        one picture, mixing_compare.png in the first run's folder, of each
        run's mixing index and of each run's first-minus-second species
        mean height, a line per run named by its folder, from the analysis
        --group names (default: the one named `segregation`, else the first).
    render.py phase RUN_DIR [RUN_DIR ...] [--out FILE]
        a phase diagram: Gamma against frequency, one marker per run and
        outcome (top, middle, bottom, mixed). Gamma and f come from the
        vibrating_box block of the scene text in the file's `scenario`
        attribute (its provenance; Gamma = A (2 pi f)^2 / g when the scene
        gives the amplitude); the outcome from RUN_DIR/segregation.txt, or
        the last row of the heavy_position series.
    render.py study STUDY_DIR [--error COLUMN] [--out FILE]
        a study's error against cost (granflow study): wall time against
        the RMS difference of the mixing index from point 0 (or --error,
        a column of STUDY_DIR/study.csv), log axes (wall time linear when
        it spans less than a decade), the Pareto front of that error joined
        and marked (its points named on stderr), each point labelled with
        its settings; point 0 (error 0) drawn at the bottom edge. Default
        STUDY_DIR/study.png.

Pictures go to RUN_DIR/pictures/ (phase: the first RUN_DIR's parent folder,
phase.png) unless --out says otherwise; each path written is printed.
Needs Debian's python3-matplotlib, python3-h5py, python3-yaml
(tools/install-deps.sh installs them).
"""
import argparse
import csv
import math
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

# Colours by species name, so that bronze looks like bronze in every picture;
# other names take the next colour of a qualitative palette.
NAMED_COLOURS = {"bronze": "#c07a2c", "glass": "#6fa8dc", "x": "#6aa84f"}
PALETTE = ["#c07a2c", "#6fa8dc", "#6aa84f", "#8e7cc3", "#e06666", "#f1c232", "#666666"]
OUTCOME_MARKERS = {"top": ("^", "#c07a2c"), "middle": ("s", "#6aa84f"), "bottom": ("v", "#3d85c6"),
                   "mixed": ("o", "#999999"), "unknown": ("x", "#000000")}


class Failure(Exception):
    pass


def species_colours(names):
    out = []
    spare = [c for c in PALETTE if c not in NAMED_COLOURS.values()] + PALETTE
    for n in names:
        c = NAMED_COLOURS.get(n.lower())
        if c is None or c in out:
            c = next((x for x in spare if x not in out), "#000000")
        out.append(c)
    return out


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def open_run(run_dir, name):
    path = run_dir if os.path.isfile(run_dir) else os.path.join(run_dir, name)
    if not os.path.isfile(path):
        raise Failure(f"{path}: no such file (a run folder of the hdf5 writer holds {name}; --file names another)")
    try:
        return h5py.File(path, "r"), path
    except OSError as e:
        raise Failure(f"{path}: not a readable HDF5 file ({e})")


def pictures_dir(run_dir, out):
    d = out or os.path.join(run_dir if os.path.isdir(run_dir) else os.path.dirname(run_dir) or ".", "pictures")
    os.makedirs(d, exist_ok=True)
    return d


# ---- snapshots --------------------------------------------------------------------

def gas_arrows(f, snap_name, field):
    """Cell centres (x, z) and the field's (x, z) components averaged over y, or None."""
    if "grid" not in f or snap_name not in f["grid"] or field not in f["grid"][snap_name]:
        return None
    g = f["grid"]
    data = np.asarray(f["grid"][snap_name][field], dtype=float)
    if data.ndim != 4 or data.shape[3] != 3:
        return None
    origin, spacing = np.asarray(g.attrs["origin"]), np.asarray(g.attrs["spacing"])
    mean = data.mean(axis=1)  # [nz][nx][3], averaged over y
    nz, nx = mean.shape[0], mean.shape[1]
    xc = origin[0] + spacing[0] * (np.arange(nx) + 0.5)
    zc = origin[2] + spacing[2] * (np.arange(nz) + 0.5)
    X, Z = np.meshgrid(xc, zc)
    return X, Z, mean[:, :, 0], mean[:, :, 2]


def cmd_snapshots(a):
    f, path = open_run(a.run_dir, a.file)
    with f:
        if "snapshots" not in f or len(f["snapshots"]) == 0:
            raise Failure(f"{path}: no snapshots (the hdf5 writer's snapshot_every, or a run stopped before t0?)")
        names = sorted(f["snapshots"].keys())
        if a.last:
            names = names[-1:]
        elif a.index:
            bad = [k for k in a.index if not 0 <= k < len(names)]
            if bad:
                raise Failure(f"--index {bad[0]}: the file has snapshots 0..{len(names) - 1}")
            names = [names[k] for k in a.index]
        species = [text(s) for s in f["species/names"][()]] if "species" in f else []
        colours = species_colours(species)
        # One frame for all pictures, so that a sequence lines up.
        lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
        for n in names:
            s = f["snapshots"][n]
            if "position" not in s or "radius" not in s:
                raise Failure(f"{path}: snapshot {n} lacks position or radius (the writer's `fields`)")
            x, r = np.asarray(s["position"]), np.asarray(s["radius"])
            if len(r):
                lo = np.minimum(lo, [np.min(x[:, 0] - r), np.min(x[:, 2] - r)])
                hi = np.maximum(hi, [np.max(x[:, 0] + r), np.max(x[:, 2] + r)])
        if not np.all(np.isfinite(lo)):
            lo, hi = np.array([0.0, 0.0]), np.array([1e-3, 1e-3])
        pad = 0.03 * max(hi - lo)
        lo, hi = lo - pad, hi + pad
        if a.zrange:
            if not a.zrange[1] > a.zrange[0]:
                raise Failure(f"--zrange {a.zrange[0]:g} {a.zrange[1]:g}: the top must be above the bottom (mm)")
            lo[1], hi[1] = a.zrange[0] / 1e3, a.zrange[1] / 1e3
        out = pictures_dir(a.run_dir, a.out)
        for n in names:
            s = f["snapshots"][n]
            x, r = np.asarray(s["position"]), np.asarray(s["radius"])
            sp = np.asarray(s["species"]) if "species" in s else np.zeros(len(r), dtype=int)
            order = np.argsort(-x[:, 1]) if len(r) else np.arange(0)  # far (large y) first, front last
            x, r, sp = x[order], r[order], sp[order]
            mm = 1e3
            width = (hi[0] - lo[0]) * mm
            height = (hi[1] - lo[1]) * mm
            fig_w = 6.0
            fig_h = max(2.5, min(12.0, fig_w * height / width + 0.8))
            fig, ax = plt.subplots(figsize=(fig_w, fig_h), dpi=a.dpi)
            face = [colours[k] if 0 <= k < len(colours) else "#000000" for k in sp]
            ax.add_collection(EllipseCollection(2 * r * mm, 2 * r * mm, np.zeros(len(r)), units="xy",
                                                offsets=np.column_stack([x[:, 0] * mm, x[:, 2] * mm]),
                                                offset_transform=ax.transData, facecolors=face,
                                                edgecolors="none"))
            arrows = gas_arrows(f, n, a.vectors or "drag")
            if arrows is not None:
                X, Z, U, W = arrows
                # (a field that is zero everywhere, the drag at t = 0, has no
                # length scale: matplotlib's autoscale would divide by zero)
                if np.any(np.hypot(U, W) > 0):
                    ax.quiver(X * mm, Z * mm, U, W, color="k", width=0.003, zorder=3)
            elif a.vectors:
                print(f"render.py: {path}: no gas field '{a.vectors}' (3 components per cell) with snapshot {n}: "
                      "particles only", file=sys.stderr)
            ax.set_xlim(lo[0] * mm, hi[0] * mm)
            ax.set_ylim(lo[1] * mm, hi[1] * mm)
            ax.set_aspect("equal")
            ax.set_xlabel("x [mm]")
            ax.set_ylabel("z [mm]")
            title = f"t = {float(s.attrs['time']):.4g} s"
            if a.zrange and len(r):
                above = int(np.count_nonzero(x[:, 2] - r > hi[1]))
                below = int(np.count_nonzero(x[:, 2] + r < lo[1]))
                if above or below:
                    title += f" ({above} particles above the frame, {below} below)"
            ax.set_title(title)
            present = sorted(set(int(k) for k in sp))
            handles = [Line2D([], [], marker="o", linestyle="", markersize=8, markerfacecolor=colours[k],
                              markeredgecolor="none", label=species[k]) for k in present if k < len(species)]
            if handles:
                ax.legend(handles=handles, loc="upper right", framealpha=0.9)
            fig.tight_layout()
            target = os.path.join(out, f"snapshot_{n}.png")
            fig.savefig(target)
            plt.close(fig)
            print(target)


# ---- mixing -----------------------------------------------------------------------

def segregation_groups(f):
    if "series" not in f:
        return []
    return [k for k, g in f["series"].items() if isinstance(g, h5py.Group) and "mixing_index" in g]


def series_columns(run_dir, f, groups):
    """The series as {"INSTANCE.QUANTITY": array, "time": array}: from the HDF5
    file, or from RUN_DIR/series.csv (scalar_series) when that has more rows
    (the CSV writer often runs at the analysis's rate, the HDF5 writer at the
    snapshots'). Returns (columns, source)."""
    csv_path = os.path.join(run_dir, "series.csv")
    if os.path.isfile(csv_path):
        with open(csv_path, newline="") as fh:
            rows = list(csv.reader(fh))
        if len(rows) > 1 and "time" in rows[0] and len(rows) - 1 > f["series/time"].shape[0]:
            head = rows[0]
            if all(f"{g}.mixing_index" in head for g in groups):
                data = np.array([[float(x) if x else np.nan for x in r] for r in rows[1:] if len(r) == len(head)])
                return {h: data[:, k] for k, h in enumerate(head)}, csv_path
    cols = {"time": np.asarray(f["series/time"])}
    for gname in groups:
        for key, d in f["series"][gname].items():
            if isinstance(d, h5py.Dataset) and d.ndim == 1:
                cols[f"{gname}.{key}"] = np.asarray(d)
    return cols, f.filename


def read_segregation_csv(csv_path):
    """The segregation series from series.csv alone (a run folder kept by
    `granflow sweep --keep`, without particles.h5): the analyses are the
    columns INSTANCE.mixing_index, the species those of INSTANCE.mean_height_*
    in the order the analysis wrote them."""
    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    head = rows[0] if rows else []
    groups = [h[: -len(".mixing_index")] for h in head if h.endswith(".mixing_index")]
    if "time" not in head or not groups or len(rows) < 2:
        raise Failure(f"{csv_path}: no time and mixing index columns (add a `segregation` component and a "
                      "scalar_series writer to the scene)")
    data = np.array([[float(x) if x else np.nan for x in r] for r in rows[1:] if len(r) == len(head)])
    cols = {h: data[:, k] for k, h in enumerate(head)}
    prefix = f"{groups[0]}.mean_height_"
    species = [h[len(prefix):] for h in head if h.startswith(prefix)]
    return csv_path, groups, cols, csv_path, species


def read_segregation(run_dir, file):
    """A run's segregation series: (path, groups, columns, source, species names)."""
    csv_path = os.path.join(run_dir, "series.csv")
    if os.path.isdir(run_dir) and not os.path.exists(os.path.join(run_dir, file)) and os.path.isfile(csv_path):
        return read_segregation_csv(csv_path)
    f, path = open_run(run_dir, file)
    with f:
        groups = segregation_groups(f)
        if not groups:
            raise Failure(f"{path}: no mixing index in /series (add a `segregation` component to the scene)")
        cols, source = series_columns(run_dir, f, groups)
        species = [text(s) for s in f["species/names"][()]] if "species" in f else []
    return path, groups, cols, source, species


def height_key(gname, species):
    """The column of one species' mean height in the analysis gname's series."""
    return f"{gname}.mean_height_" + re.sub(r"[^A-Za-z0-9_]", "_", species)


def mixing_axis(ax):
    ax.set_ylabel("Lacey mixing index")
    ax.set_ylim(-0.05, 1.1)
    ax.axhline(1.0, color="#999999", linewidth=0.8, linestyle=":")


def wrapped(text, width=70):
    """A title in lines of at most about `width` characters, broken after
    '_', ',' or a space: a sweep point's folder name can be 150 long."""
    lines, line = [], ""
    for part in re.split(r"(?<=[_, ])", text):
        if line and len(line) + len(part) > width:
            lines.append(line)
            line = ""
        line += part
    return "\n".join(lines + [line])


def cmd_mixing(a):
    if len(a.run_dirs) > 1:
        return cmd_mixing_compare(a)
    a.run_dir = a.run_dirs[0]
    _, groups, cols, source, species = read_segregation(a.run_dir, a.file)
    t = cols["time"]
    print(f"render.py: mixing: {len(t)} samples from {source}", file=sys.stderr)
    out = pictures_dir(a.run_dir, a.out)
    for gname in groups:
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), dpi=a.dpi, sharex=True)
        m = cols[f"{gname}.mixing_index"]
        top.plot(t, m, color="k")
        mixing_axis(top)
        top.set_title(wrapped(f"{os.path.basename(os.path.abspath(a.run_dir))}: segregation ({gname})"), fontsize=10)
        colours = species_colours(species)
        for k, s in enumerate(species):
            key = height_key(gname, s)
            if key in cols:
                bottom.plot(t, cols[key], color=colours[k], label=s)
        bottom.set_ylabel("mean height / bed height")
        bottom.set_xlabel("t [s]")
        bottom.set_ylim(0, 1)
        bottom.legend(loc="best")
        final = cols.get(f"{gname}.final_state_time")
        if final is not None and len(final):
            tf = float(final[-1])
            if math.isfinite(tf):
                for ax in (top, bottom):
                    ax.axvline(tf, color="#cc0000", linestyle="--", linewidth=1)
                top.text(tf, 1.02, " final state", color="#cc0000", va="bottom")
        bottom.text(0.99, 0.02, f"{len(t)} samples from {os.path.basename(source)}", transform=bottom.transAxes,
                    ha="right", va="bottom", fontsize=8, color="#555555")
        fig.tight_layout()
        target = os.path.join(out, f"mixing_{gname}.png" if len(groups) > 1 else "mixing.png")
        fig.savefig(target)
        plt.close(fig)
        print(target)


def cmd_mixing_compare(a):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), dpi=a.dpi, sharex=True)
    pair = None
    for k, run_dir in enumerate(a.run_dirs):
        path, groups, cols, source, species = read_segregation(run_dir, a.file)
        gname = a.group or ("segregation" if "segregation" in groups else groups[0])
        if gname not in groups:
            raise Failure(f"{path}: no segregation analysis '{gname}' in /series (it has {', '.join(groups)})")
        print(f"render.py: mixing: {run_dir}: {len(cols['time'])} samples of {gname} from {source}", file=sys.stderr)
        label = os.path.basename(os.path.abspath(run_dir))
        colour = PALETTE[(k + 3) % len(PALETTE)] if k else "k"
        t = cols["time"]
        top.plot(t, cols[f"{gname}.mixing_index"], color=colour, label=label, linewidth=1.5)
        keys = [height_key(gname, s) for s in species[:2]]
        if len(keys) < 2 or not all(key in cols for key in keys):
            raise Failure(f"{path}: {gname} lacks the mean height of its first two species ({', '.join(species[:2])})")
        if pair is None:
            pair = species[:2]
        elif species[:2] != pair:
            raise Failure(f"{path}: its first two species are {species[:2]}, the first run's are {pair}")
        bottom.plot(t, cols[keys[0]] - cols[keys[1]], color=colour, label=label, linewidth=1.5)
    mixing_axis(top)
    top.legend(loc="best", fontsize=8)
    top.set_title(wrapped("segregation: " + ", ".join(os.path.basename(os.path.abspath(r)) for r in a.run_dirs)),
                  fontsize=10)
    bottom.axhline(0.0, color="#999999", linewidth=0.8, linestyle=":")
    bottom.set_ylabel(f"mean height / bed height:\n{pair[0]} minus {pair[1]}")
    bottom.set_xlabel("t [s]")
    fig.tight_layout()
    target = os.path.join(pictures_dir(a.run_dirs[0], a.out), "mixing_compare.png")
    fig.savefig(target)
    plt.close(fig)
    print(target)


# ---- phase diagram ---------------------------------------------------------------

UNIT = {"hz": 1.0, "khz": 1e3, "m": 1.0, "mm": 1e-3, "um": 1e-6, "cm": 1e-2, "nm": 1e-9, "m/s^2": 1.0, "": 1.0}


def si(value, what):
    if isinstance(value, (int, float)):
        return float(value)
    m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([A-Za-z/^0-9]*)\s*", str(value))
    if not m or m.group(2).lower() not in UNIT:
        raise Failure(f"{what} = '{value}': expected a number with Hz, m, mm or um")
    return float(m.group(1)) * UNIT[m.group(2).lower()]


def shaking(scene_text, where):
    import yaml  # Debian's python3-yaml
    try:
        scene = yaml.safe_load(scene_text) or {}
    except yaml.YAMLError as e:
        raise Failure(f"{where}: the scenario text does not parse ({e})")
    boxes = [(k, c) for k, c in (scene.get("components") or {}).items()
             if isinstance(c, dict) and c.get("type") == "vibrating_box"]
    if not boxes:
        raise Failure(f"{where}: the scene has no vibrating_box component: no Gamma and frequency to place it")
    name, box = boxes[0]
    f = si(box.get("frequency"), f"{where}: {name}.frequency")
    if box.get("gamma") is not None:
        return si(box["gamma"], f"{where}: {name}.gamma"), f
    g = si(box.get("g", 9.81), f"{where}: {name}.g")
    a = si(box.get("amplitude", 0), f"{where}: {name}.amplitude")
    return a * (2 * math.pi * f) ** 2 / g, f


def outcome(run_dir, f):
    p = os.path.join(run_dir, "segregation.txt")
    if os.path.isfile(p):
        with open(p) as fh:
            for line in fh:
                m = re.match(r"\s*outcome\s*=\s*(\w+)", line)
                if m:
                    return m.group(1)
    for gname in segregation_groups(f):
        pos = np.asarray(f["series"][gname]["heavy_position"]) if "heavy_position" in f["series"][gname] else []
        if len(pos) and math.isfinite(pos[-1]):
            return {0: "mixed", 1: "bottom", 2: "middle", 3: "top"}.get(int(round(pos[-1])), "unknown")
    return "unknown"


def cmd_phase(a):
    points = []
    for run in a.run_dirs:
        f, path = open_run(run, a.file)
        with f:
            scene = text(f.attrs["scenario"]) if "scenario" in f.attrs else None
            if scene is None:
                raise Failure(f"{path}: no `scenario` attribute (not written by granflow's hdf5 writer?)")
            gamma, freq = shaking(scene, path)
            points.append((freq, gamma, outcome(run if os.path.isdir(run) else os.path.dirname(run), f), run))
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=a.dpi)
    seen = set()
    for freq, gamma, res, _ in points:
        marker, colour = OUTCOME_MARKERS.get(res, OUTCOME_MARKERS["unknown"])
        ax.scatter([freq], [gamma], marker=marker, s=80, color=colour, label=None if res in seen else res)
        seen.add(res)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("Gamma = A (2 pi f)^2 / g")
    ax.set_title("where the heavy species ends up")
    ax.legend(loc="best")
    ax.margins(0.15)
    fig.tight_layout()
    target = a.out or os.path.join(os.path.dirname(os.path.abspath(a.run_dirs[0])), "phase.png")
    os.makedirs(os.path.dirname(os.path.abspath(target)), exist_ok=True)
    fig.savefig(target)
    plt.close(fig)
    for freq, gamma, res, run in points:
        print(f"{run}: f = {freq:g} Hz, Gamma = {gamma:.3g}: {res}")
    print(target)


def cmd_study(a):
    table = os.path.join(a.study_dir, "study.csv")
    if not os.path.exists(table):
        raise Failure(f"{table}: no such file (run `granflow study` first)")
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise Failure(f"{table}: no points")
    if a.error not in rows[0]:
        raise Failure(f"{table}: no column {a.error!r} (columns: {', '.join(rows[0])})")
    axes = list(rows[0])[1:list(rows[0]).index("status")]
    pts = []
    for r in rows:
        try:
            cost, err = float(r["wall_s"]), float(r[a.error])
        except ValueError:
            continue  # a point that did not finish
        label = ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in axes)
        if len(label) > 32:  # (linked keys make long labels that squeeze the plot)
            label = label[:31] + "..."
        pts.append((cost, err, r["pareto"] == "yes", label, r.get("same_outcome", "")))
    if not pts:
        raise Failure(f"{table}: no finished point with a {a.error}")
    # The front for the error drawn (study.csv marks it for mixing_rms).
    pts = [(c, e, not any(c2 <= c and e2 <= e and (c2 < c or e2 < e) for c2, e2, *_ in pts), l, s)
           for c, e, _, l, s in pts]
    positive = [e for _, e, _, _, _ in pts if e > 0]
    floor = min(positive) / 3 if positive else 1e-6
    fig, ax = plt.subplots(figsize=(7, 4.8), dpi=a.dpi)
    front = sorted((c, max(e, floor)) for c, e, on, _, _ in pts if on)
    if front:
        ax.plot([c for c, _ in front], [e for _, e in front], "-", color="#d62728", lw=1.5, label="Pareto front")
    for cost, err, on, label, same in pts:
        marker = "o" if same != "no" else "x"
        ax.scatter([cost], [max(err, floor)], marker=marker, s=60, color="#d62728" if on else "#7f7f7f", zorder=3)
        ax.annotate(label, (cost, max(err, floor)), textcoords="offset points", xytext=(5, 5), fontsize=7)
    # A log axis for wall times spread over a decade or more; within one
    # decade matplotlib's log axis labels every minor tick, overlapping.
    costs = [c for c, *_ in pts]
    if max(costs) >= 10 * min(costs):
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"{a.error} against point 0 (point 0 drawn at {floor:.2g})")
    ax.set_title("error against cost (x: final outcome differs from point 0)", fontsize=10)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    target = a.out or os.path.join(a.study_dir, "study.png")
    on_front = sorted((c, l) for c, _, on, l, _ in pts if on)
    print(f"Pareto front of {a.error} against wall time: " + "; ".join(l for _, l in on_front), file=sys.stderr)
    fig.savefig(target)
    plt.close(fig)
    print(target)


def main(argv):
    p = argparse.ArgumentParser(prog="render.py", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--file", default="particles.h5", help="HDF5 file inside each run folder (default particles.h5)")
    common.add_argument("--dpi", type=int, default=120)
    s = sub.add_parser("snapshots", parents=[common], help="one PNG per snapshot")
    s.add_argument("run_dir")
    s.add_argument("--out", help="folder for the pictures (default RUN_DIR/pictures)")
    s.add_argument("--last", action="store_true", help="only the last snapshot")
    s.add_argument("--index", type=int, nargs="+", help="only these snapshots (0-based)")
    s.add_argument("--vectors", help="gas field drawn as arrows per cell (default: drag, when present)")
    s.add_argument("--zrange", type=float, nargs=2, metavar=("ZMIN", "ZMAX"),
                   help="vertical extent of the frame in mm (default: all particles of the snapshots drawn); "
                        "the title counts the particles outside it")
    m = sub.add_parser("mixing", parents=[common], help="mixing index and mean heights over time (of one run, "
                                                            "or several drawn together)")
    m.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    m.add_argument("--out", help="folder for the picture (default the first RUN_DIR's pictures/)")
    m.add_argument("--group", help="with several RUN_DIRs: the segregation analysis drawn (default `segregation` "
                                   "where the runs have one, else each run's first)")
    ph = sub.add_parser("phase", parents=[common], help="Gamma against frequency, a marker per outcome")
    ph.add_argument("run_dirs", nargs="+")
    ph.add_argument("--out", help="PNG file (default: phase.png beside the first RUN_DIR)")
    st = sub.add_parser("study", parents=[common], help="a study's error against cost, Pareto front marked")
    st.add_argument("study_dir")
    st.add_argument("--error", default="mixing_rms", help="the error column of study.csv (default mixing_rms)")
    st.add_argument("--out", help="PNG file (default STUDY_DIR/study.png)")
    a = p.parse_args(argv)
    try:
        {"snapshots": cmd_snapshots, "mixing": cmd_mixing, "phase": cmd_phase, "study": cmd_study}[a.command](a)
    except Failure as e:
        print(f"render.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
