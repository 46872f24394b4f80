#!/usr/bin/python3
"""Where the error of a k-sweep solve sits: reads the dump of `compacta-bench-error --dump FILE
--dump-k K` (one line per disk: "d x y dvx dvy dw vx_ref vy_ref"; per contact: "c x y state_ref
state_k fn_ref fn_k ft_ref ft_k tr_ref tr_k") and prints

* the share of the velocity error (Σ|Δv|²) in the moving block (|v_y| > 0.3 in the reference),
* the share of the block's error held by the mean of Δv over horizontal layers of 2 r, over
  square cells of 2, 4, 8, 16 r and over the whole block: how smooth the error field is,
* the contacts whose state differs from the reference's and their share of the force error,
  and the force error by reference state (0 open, 1 closed sticking, |2 sliding, |4 rolling).

    /usr/bin/python3 bench/error_structure.py DUMP [DUMP ...]

docs/performance.md, "The Newton correction of the normal impulses", quotes its output.
"""
import sys

import numpy as np


def read(path):
    disks, contacts = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            (disks if p[0] == "d" else contacts).append([float(x) for x in p[1:]])
    return np.array(disks), np.array(contacts)


def share_in_means(keys, dvx, dvy, mask, total):
    held = 0.0
    for k in np.unique(keys[mask]):
        m = mask & (keys == k)
        held += m.sum() * (dvx[m].mean() ** 2 + dvy[m].mean() ** 2)
    return held / total


def report(path):
    disks, contacts = read(path)
    x, y, dvx, dvy, _dw, _vx, vy = disks.T
    moving = np.abs(vy) > 0.3
    e2 = dvx**2 + dvy**2
    total = e2[moving].sum()
    print(f"{path}: {len(x)} disks, {moving.sum()} in the moving block "
          f"(y {y[moving].min():.1f} to {y[moving].max():.1f})")
    print(f"  share of sum|dv|^2 in the moving block: {e2[moving].sum() / e2.sum():.3f}")
    print("  share of the block's error in the means over")
    print(f"    layers of 2 r: {share_in_means(np.floor(y / 2), dvx, dvy, moving, total):.3f}")
    for h in (2, 4, 8, 16):
        keys = np.floor(x / h) * 100000 + np.floor(y / h)
        print(f"    cells of {h} r: {share_in_means(keys, dvx, dvy, moving, total):.3f}")
    whole = moving.sum() * (dvx[moving].mean() ** 2 + dvy[moving].mean() ** 2) / total
    print(f"    the whole block: {whole:.3f}")
    if len(contacts) == 0:
        return
    sr = contacts[:, 2].astype(int)
    sk = contacts[:, 3].astype(int)
    ef = (np.abs(contacts[:, 5] - contacts[:, 4]) + np.abs(contacts[:, 7] - contacts[:, 6]) +
          np.abs(contacts[:, 9] - contacts[:, 8]))
    differ = sr != sk
    print(f"  contacts {len(sr)}; state differs from the reference at {differ.sum()} "
          f"({100 * differ.mean():.1f} %), holding {ef[differ].sum() / ef.sum():.3f} of the "
          "force error")
    for s in np.unique(sr):
        m = sr == s
        print(f"    reference state {s}: {m.sum()} contacts, {ef[m].sum() / ef.sum():.3f} of the "
              f"force error, {(differ & m).sum()} in another state")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for p in sys.argv[1:]:
        report(p)
