#!/usr/bin/python3
"""Map every mesh of a folder onto one template, with a progress bar.

    PYTHONPATH=build/python /usr/bin/python3 src/python/examples/batch_map.py TEMPLATE FOLDER OUT_DIR

Each mesh is mapped onto the template; a mesh that cannot be mapped is listed with its one-line
reason and the batch goes on. OUT_DIR/summary.json lists per mesh its certificate, distortion and
time, and OUT_DIR/<name>.npz holds the meta-mesh arrays (positions on both surfaces, faces).
"""
import json
import os
import sys
import time

import numpy as np

import topomap


def progress(done, total, name):
    width = 30
    filled = int(width * done / max(total, 1))
    sys.stdout.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {name[:40]:40}")
    sys.stdout.flush()


def main(template, folder, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    names = sorted(n for n in os.listdir(folder) if n.lower().endswith((".off", ".obj", ".ply", ".stl")))
    summary = []
    for i, name in enumerate(names):
        progress(i, len(names), name)
        start = time.monotonic()
        try:
            m = topomap.map(os.path.join(folder, name), None, template, None)
        except ValueError as e:
            summary.append({"mesh": name, "valid": False, "error": str(e)})
            continue
        np.savez(os.path.join(out_dir, os.path.splitext(name)[0] + ".npz"), source=m.source_positions, target=m.target_positions, faces=m.faces)
        summary.append({"mesh": name, "valid": m.certificate["valid"], "f_star": m.f_star,
                        "symmetric_dirichlet_mean": m.distortion["symmetric_dirichlet"]["mean"], "seconds": time.monotonic() - start})
    progress(len(names), len(names), "done")
    print()
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    failed = [s for s in summary if not s["valid"]]
    print(f"batch_map: {len(summary) - len(failed)} of {len(summary)} mapped; summary in {out_dir}/summary.json")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
