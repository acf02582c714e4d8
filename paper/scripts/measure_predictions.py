#!/usr/bin/env python3
"""Per-run measures of paper/predictions.md from two fig3 sweeps (needs h5py, numpy).

    python3 paper/scripts/measure_predictions.py REST.h5 DISPLACED.h5

REST.h5 is `fig3 --n 291 --range 1:30 --out REST.h5`, DISPLACED.h5 the same with
`--set u0=1`. For every torque ratio it prints whether the steady part impacts, the
number of force levels (sorted steady peak forces more than 2 % apart start a new level:
about k levels per contact for a period-k orbit, tens for an irregular one), the contacts
hit, the mean speed, the run status, and whether the two starts end in different regimes
(one impacting and the other not, or mean speeds more than 1 % apart).
"""
import sys

import h5py
import numpy as np


def runs(path):
    f = h5py.File(path, "r")
    r = f["sweep/torque_ratio"][:]
    off = f["impacts/offsets"][:]
    force = f["impacts/peak_force"][:]
    contact = f["impacts/contact"][:]
    speed = f["sweep/mean_speed"][:]
    status = f["sweep/status"][:]
    out = []
    for i in range(len(r)):
        fs = np.sort(force[off[i]:off[i + 1]])
        levels = 0 if len(fs) == 0 else 1 + int(np.sum(fs[1:] > 1.02 * fs[:-1]))
        hit = sorted(set(contact[off[i]:off[i + 1]].tolist()))
        out.append((r[i], len(fs) > 0, levels, hit, speed[i], status[i]))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = runs(sys.argv[1]), runs(sys.argv[2])
    print("T/Ta     impacting levels contacts        speed   status | displaced: impacting levels speed  differs")
    for (r, ia, la, ha, sa, st), (_, ib, lb, _, sb, _) in zip(a, b):
        differs = ia != ib or abs(sa - sb) > 0.01 * max(abs(sa), abs(sb))
        print(f"{r:7.3f}  {ia!s:9} {la:6d} {str(ha):14} {sa:7.4f} {st:6d} | {ib!s:9} {lb:6d} {sb:7.4f} {'yes' if differs else ''}")


if __name__ == "__main__":
    main()
