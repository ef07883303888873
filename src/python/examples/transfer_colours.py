#!/usr/bin/python3
"""Carry a colour field from one surface to another through a topomap map.

    PYTHONPATH=build/python /usr/bin/python3 src/python/examples/transfer_colours.py SOURCE TARGET OUT.ply

The source is coloured by its own height (a smooth field any analysis could produce), the map
carries it to the target's vertices, and OUT.ply is the target with those colours.
"""
import sys

import numpy as np

import topomap


def main(source, target, out):
    m = topomap.map(source, None, target, None)
    # the source's vertices, in file order: the meta-vertex of each, on the source
    height = m.source_positions[m.source_vertex][:, 2]
    t = (height - height.min()) / max(np.ptp(height), 1e-300)
    colours = np.stack([255 * t, 80 + 100 * (1 - t), 255 * (1 - t)], axis=1)
    on_target = m.transfer(colours)
    points = m.target_positions[m.target_vertex]  # the target's vertices, in file order
    faces = topomap_faces(target)
    with open(out, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(points)}\nproperty double x\nproperty double y\nproperty double z\n"
                f"property uchar red\nproperty uchar green\nproperty uchar blue\nelement face {len(faces)}\n"
                "property list uchar int vertex_indices\nend_header\n")
        for p, c in zip(points, np.clip(np.rint(on_target), 0, 255).astype(int)):
            f.write(f"{p[0]!r} {p[1]!r} {p[2]!r} {c[0]} {c[1]} {c[2]}\n")
        for face in faces:
            f.write(f"3 {face[0]} {face[1]} {face[2]}\n")
    print(f"transfer_colours: {m.distortion['symmetric_dirichlet']['mean']:.3f} mean symmetric Dirichlet, "
          f"certified {m.certificate['valid']}, wrote {out}")


def topomap_faces(path):
    """The target's triangles, read from its OFF file (the example keeps to OFF)."""
    tokens = [t for line in open(path) for t in line.split("#", 1)[0].split()]
    nv, nf = int(tokens[1]), int(tokens[2])
    at = 4 + 3 * nv
    faces = []
    for _ in range(nf):
        faces.append([int(x) for x in tokens[at + 1:at + 4]])
        at += 1 + int(tokens[at])
    return faces


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
