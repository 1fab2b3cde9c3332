#!/usr/bin/env python3
"""The same residue-class walk as subdepth's (curves + surfaces, shared-j product), in numpy
float64: a speed reference, not exact. Reads the masks printed by
`bench-walk --masks` and prints `scheme mode K seconds` lines (best of REPS).

Usage: numpy_walk.py MASKS.json K[,K...] [REPS]
"""
import json
import sys
import time

import numpy as np

BATCH = 1 << 15


def maps(d):
    """T_0, T_1 as L x L matrices on vectors padded to L = len(d): (T_e w)_q = sum_p d[e+2q-p] w_p."""
    n = len(d)
    t = np.zeros((2, n, n))
    for e in (0, 1):
        for q in range(n):
            for p in range(n):
                i = e + 2 * q - p
                if 0 <= i < n:
                    t[e, q, p] = d[i]
    return t


def walk(masks, k_max):
    """max_r of each mask's class norm, and of the first two's product, for levels 1..k_max."""
    ts = [maps(np.array(m, dtype=float)) for m in masks]
    best = np.zeros((k_max, len(masks) + 1))

    def rec(ws, level):
        # ws[i]: a batch of class vectors of mask i at `level` (rows).
        for e in (0, 1):
            cs = [w @ t[e].T for w, t in zip(ws, ts)]
            norms = [np.abs(c).sum(axis=1) for c in cs]
            b = best[level]
            for i, n in enumerate(norms):
                b[i] = max(b[i], n.max())
            if len(norms) >= 2:
                b[-1] = max(b[-1], (norms[0] * norms[1]).max())
            if level + 1 < k_max:
                yield level + 1, cs

    def run(ws, level):
        # Depth-first over batches, doubling a batch until it holds BATCH classes.
        children = list(rec(ws, level))
        if not children:
            return
        lvl = children[0][0]
        if len(children) == 2 and children[0][1][0].shape[0] * 2 <= BATCH:
            run([np.vstack([a, b]) for a, b in zip(children[0][1], children[1][1])], lvl)
        else:
            for _, cs in children:
                run(cs, lvl)

    start = [np.eye(len(m))[:1] for m in masks]
    run(start, 0)
    return best


def main():
    data = json.load(open(sys.argv[1]))
    ks = [int(k) for k in sys.argv[2].split(",")]
    reps = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for row in data:
        masks = [row["f"], row["d"]] + ([row["curve"]] if row["mode"] == "paper" else [])
        for k in ks:
            t = min(timed(masks, k) for _ in range(reps))
            print(row["scheme"], row["mode"], k, f"{t:.4f}", flush=True)


def timed(masks, k):
    t0 = time.perf_counter()
    walk(masks, k)
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
