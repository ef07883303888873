#!/usr/bin/python3
"""paper_repro/run.sh --quick end to end: every figure exists at its stated size and is not blank,
Table 1's seven rows are certified with the paper's g', the overlay gallery's cases certified, the HTML index links only files that exist, and a missing
renderer is one line naming the package, exit 1, no output folder.
Usage: test_paper_repro.py BUILD_DIR WORK_DIR"""
import csv
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def read_png(path):
    """8-bit RGB/RGBA PNG (what POV-Ray writes) as an (h, w, channels) array: our own decoder."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    at, idat, width = 8, b"", None
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (path, depth, colour)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    raw = zlib.decompress(idat)
    stride = width * channels
    img = np.zeros((height, stride), dtype=np.int64)
    prev = np.zeros(stride, dtype=np.int64)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int64)
        out = np.zeros(stride, dtype=np.int64)
        if f == 0:
            out = line
        elif f == 2:
            out = (line + prev) % 256
        else:  # sub, average, paeth: depend on the left neighbour
            for x in range(stride):
                a = out[x - channels] if x >= channels else 0
                b, c = prev[x], (prev[x - channels] if x >= channels else 0)
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                out[x] = (line[x] + pred) % 256
        img[y] = out
        prev = out
    return img.reshape(height, width, channels)


def main(build, work):
    out = os.path.join(work, "paper_repro")
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, PAPER_REPRO_OUT=out)
    r = subprocess.run(["bash", os.path.join(ROOT, "paper_repro", "run.sh"), "--quick", build], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]

    figures = json.load(open(os.path.join(out, "figures.json")))
    made = [f for f in figures if f["file"]]
    assert len(made) >= 13, [f["figure"] for f in made]  # figures 1-11, the morph strip and the gallery
    for f in made:
        img = read_png(os.path.join(out, f["file"]))
        assert img.shape[:2] == (f["height"], f["width"]), (f["file"], img.shape)
        rgb = img[:, :, :3].astype(float)
        assert rgb.var() > 100, (f["file"], rgb.var())  # not blank
        obj = rgb[(rgb < 250).any(axis=2)]  # the object region: not the white background
        assert len(obj) > 0.02 * img.shape[0] * img.shape[1], f["file"]
        colours = {tuple(c) for c in (obj // 16).astype(int)}
        assert len(colours) > 20, (f["file"], len(colours))  # shaded, coloured: many colours

    rows = list(csv.DictReader(open(os.path.join(out, "table1.csv"))))
    paper_rows = ["Lizard-Horse", "Bunny-Gargoyle", "Dirk-Skull", "2H-Torus-Vase", "Teapot-Torus", "Lock-Torus", "Face1-Face2"]
    assert all(any(r["row"].startswith(p) for r in rows) for p in paper_rows), [r["row"] for r in rows]
    for row in rows:
        assert row["certified"] == "true", row
        assert int(row["metamesh_V"]) >= int(row["V1"]) + int(row["V2"]) - 2, row  # every input vertex is a meta-vertex
        assert float(row["sd_mean"]) >= 1 and float(row["peak_MB"]) > 0, row
        if row["paper_g_prime"] != "-":
            assert row["g_prime"] == row["paper_g_prime"], row  # the same handles added by the features

    gallery = list(csv.DictReader(open(os.path.join(out, "gallery.csv"))))
    assert len(gallery) >= 9 and all(g["certified"] == "true" and g["euler"] == "1" for g in gallery), gallery
    assert sum(int(g["crossings"]) for g in gallery) > 0 and any(int(g["shared"]) == int(g["meta_vertices"]) for g in gallery)

    page = open(os.path.join(out, "index.html")).read()
    links = re.findall(r"(?:src|href)='([^']+)'", page)
    assert len(links) == len(made), links
    for link in links:
        assert os.path.exists(os.path.join(out, link)), link
    assert os.path.exists(os.path.join(out, "index.md")) and not os.path.exists(out + ".partial")

    # no POV-Ray on PATH: one line, exit 1, nothing written
    bare = os.path.join(work, "bare_path")
    shutil.rmtree(bare, ignore_errors=True)
    os.makedirs(bare)
    os.symlink(shutil.which("dirname"), os.path.join(bare, "dirname"))
    missing = os.path.join(work, "no_renderer")
    r = subprocess.run(["/bin/bash", os.path.join(ROOT, "paper_repro", "run.sh"), "--quick", build],
                       env=dict(os.environ, PATH=bare, PAPER_REPRO_OUT=missing), capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "apt-get install povray" in r.stderr, (r.returncode, r.stderr)
    assert not os.path.exists(missing) and not os.path.exists(missing + ".partial")
    print("paper_repro --quick: %d figures, %d table rows, index links %d files" % (len(made), len(rows), len(links)))


if __name__ == "__main__":
    main(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]))
