#!/usr/bin/python3
"""Midpoint subdivision of a triangle mesh, for Table 1 rows whose stand-in meshes are smaller than
the paper's: every edge split at its midpoint, every triangle into four, K times. The surface is
unchanged (the new vertices lie on the old edges); only the vertex count grows, about 4x a level.

Usage: /usr/bin/python3 paper_repro/refine.py IN.off OUT.off K
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render as R  # noqa: E402  (its OFF reader)


def subdivide(V, F):
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = len(V) + inverse.reshape(3, -1).T  # per face: the midpoints of edges 01, 12, 20
    V2 = np.vstack([V, (V[unique[:, 0]] + V[unique[:, 1]]) / 2])
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    F2 = np.vstack([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1), np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)])
    return V2, F2


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip().splitlines()[-1])
    mesh = R.read_off(sys.argv[1])
    V, F = mesh["V"], mesh["F"]
    for _ in range(int(sys.argv[3])):
        V, F = subdivide(V, F)
    with open(sys.argv[2], "w") as out:
        out.write("OFF\n%d %d 0\n" % (len(V), len(F)))
        np.savetxt(out, V, fmt="%.17g")
        np.savetxt(out, np.hstack([np.full((len(F), 1), 3), F]), fmt="%d")


if __name__ == "__main__":
    main()
