#!/usr/bin/env python3
"""Writes a LAMMPS data file of about N particles cut from, or tiled from, the
settled reference bed (bench/data/, unpacked by bench/unpack_bed.sh): fewer than 30,000 keeps
the particles that lie wholly in x < L; more repeats the bed along x (the bed
was settled against walls at x = 0 and x = 8.25 mm, so tiles touch without
overlapping). Prints the box length in metres.

    make_bed.py SOURCE N OUT
"""
import math
import sys

src, target, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
lines = open(src).read().splitlines()
start = lines.index("Atoms") + 2
atoms = [l.split() for l in lines[start:] if l.strip()]
xhi = float(next(l for l in lines if l.endswith("xlo xhi")).split()[1])
yhi = float(next(l for l in lines if l.endswith("ylo yhi")).split()[1])
zhi = float(next(l for l in lines if l.endswith("zlo zhi")).split()[1])

if target <= len(atoms):
    # Keep the particles with x + r <= L, L the smallest length that holds N.
    ends = sorted(float(a[4]) + 0.5 * float(a[2]) for a in atoms)
    length = ends[target - 1]
    chosen = [a for a in atoms if float(a[4]) + 0.5 * float(a[2]) <= length]
else:
    tiles = math.ceil(target / len(atoms))
    length = xhi * tiles
    chosen = []
    for t in range(tiles):
        for a in atoms:
            b = list(a)
            b[4] = repr(float(a[4]) + t * xhi)
            chosen.append(b)
with open(out, "w") as f:
    f.write(f"bed of {len(chosen)} particles from {src}\n\n{len(chosen)} atoms\n2 atom types\n\n")
    f.write(f"0 {length!r} xlo xhi\n0 {yhi!r} ylo yhi\n0 {zhi!r} zlo zhi\n\nAtoms\n\n")
    for k, a in enumerate(chosen):
        f.write(" ".join([str(k + 1)] + a[1:]) + "\n")
print(f"{length!r} {len(chosen)}")
