#!/usr/bin/python3
"""The Python module's calling overhead against the command, on a generated 25k + 25k pair.

A torus sampled on a 250 x 100 grid (25,000 vertices) is mapped onto a bumpy torus sampled on a
grid shifted by half a cell (25,000 vertices). The command runs end to end (files in, files
out); the module maps the same meshes from numpy arrays and reads the meta-mesh back as arrays.
The overhead is the module's wall time minus the computation it timed inside (`timings['total']`):
array conversion and validation, the worker thread's hand-off, the result arrays. Goal: at most
5% of the command's end-to-end time.

Usage: /usr/bin/python3 benchmarks/python_bench.py [--build build] [--csv python_bench.csv] [--no-relax]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def torus(nu, nv, bumps, shift):
    u = (np.arange(nu) + shift) * 2 * np.pi / nu
    v = (np.arange(nv) + shift) * 2 * np.pi / nv
    U, V = np.meshgrid(u, v, indexing="ij")
    r = 0.4 * (1 + bumps * np.sin(5 * U) * np.cos(3 * V))
    x = np.stack([(1 + r * np.cos(V)) * np.cos(U), (1 + r * np.cos(V)) * np.sin(U), r * np.sin(V)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a = i * nv + j
    b = ((i + 1) % nu) * nv + j
    c = ((i + 1) % nu) * nv + (j + 1) % nv
    d = i * nv + (j + 1) % nv
    f = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return x, f.astype(np.int64)


def write_off(path, v, f):
    with open(path, "w") as o:
        o.write(f"OFF\n{len(v)} {len(f)} 0\n")
        np.savetxt(o, v, fmt="%.17g")
        np.savetxt(o, np.hstack([np.full((len(f), 1), 3), f]), fmt="%d")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    p.add_argument("--csv", default="python_bench.csv")
    p.add_argument("--no-relax", action="store_true")
    args = p.parse_args()
    sys.path.insert(0, os.path.join(args.build, "python"))
    import topomap

    va, fa = torus(250, 100, 0.0, 0.0)
    vb, fb = torus(250, 100, 0.15, 0.5)
    work = tempfile.mkdtemp(prefix="topomap_python_bench_")
    a, b = os.path.join(work, "torus.off"), os.path.join(work, "bumpy.off")
    write_off(a, va, fa)
    write_off(b, vb, fb)
    extra = ["--no-relax"] if args.no_relax else []

    t0 = time.monotonic()
    subprocess.run([os.path.join(args.build, "topomap"), "map", a, b, "-o", os.path.join(work, "cli")] + extra, check=True, capture_output=True)
    t_cli = time.monotonic() - t0

    t0 = time.monotonic()
    m = topomap.map(va, fa, vb, fb, relax=not args.no_relax)
    arrays = (m.source_positions, m.target_positions, m.faces, m.source_vertex, m.target_vertex)
    facts = (m.f_star, m.certificate, m.distortion)
    t_py = time.monotonic() - t0
    inside = m.timings["total"]
    views = all(np.shares_memory(x, y) for x, y in ((arrays[0], m.source_positions), (arrays[1], m.target_positions)))
    overhead = t_py - inside
    share = overhead / t_cli
    assert facts[1]["valid"]

    rows = [("pair", "vertices", "metamesh_vertices", "cli_s", "python_s", "python_compute_s", "overhead_s", "overhead_of_cli", "positions_are_views", "goal_met")]
    rows.append(("torus->bumpy torus", f"{len(va)}+{len(vb)}", len(arrays[0]), f"{t_cli:.2f}", f"{t_py:.2f}", f"{inside:.2f}", f"{overhead:.3f}",
                 f"{100 * share:.2f}%", views, share <= 0.05))
    widths = [max(len(str(r[i])) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        print("  ".join(str(x).ljust(w) for x, w in zip(r, widths)))
    with open(args.csv, "w", newline="") as o:
        csv.writer(o).writerows(rows)
    print(f"wrote {args.csv}")


if __name__ == "__main__":
    main()
