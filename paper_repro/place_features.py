#!/usr/bin/python3
"""How data/features/homer_dino.json and bear_camel.json were placed: on recognisable parts found
from each mesh's own geometry (a limb's tip is its extreme vertex; a curve runs from the tip 35%
of the way back towards the body's centre, 10% for ears, crown, snout and tail), written once and committed; rerun to regenerate.
The curves were checked in the rendered figures (figures 7 and 11)."""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render as R  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mesh(name):
    return R.read_off(os.path.join(ROOT, "data", "external", name + ".off"))["V"]


def pick(V, score, where=None):
    s = np.where(where, score, -np.inf) if where is not None else score
    return V[np.argmax(s)]


def limb(V, tip, towards, fraction=0.35):
    """A curve from a limb's tip back towards a point (the body's centre), on the surface."""
    inner = tip + fraction * (towards - tip)
    near = V[np.argmin(np.linalg.norm(V - inner, axis=1))]
    return [tip.round(6).tolist(), near.round(6).tolist()]


def homer():
    V = mesh("homer")  # y up, facing +z
    c = V.mean(0)
    upper = V[:, 1] > c[1]
    f = {"right hand": limb(V, pick(V, V[:, 0], upper), c), "left hand": limb(V, pick(V, -V[:, 0], upper), c),
         "right foot": limb(V, pick(V, -V[:, 1], V[:, 0] > c[0]), c, 0.2), "left foot": limb(V, pick(V, -V[:, 1], V[:, 0] < c[0]), c, 0.2),
         "crown": limb(V, pick(V, V[:, 1]), c, 0.1)}
    head = V[:, 1] > c[1] + 0.3 * (V[:, 1].max() - c[1])
    f["nose"] = limb(V, pick(V, V[:, 2], head), c, 0.1)
    return f


def dino():
    V = mesh("dino")  # z up, facing -y, tail along +y
    c = V.mean(0)
    upper = V[:, 2] > c[2]
    f = {"right hand": limb(V, pick(V, V[:, 0], upper), c), "left hand": limb(V, pick(V, -V[:, 0], upper), c),
         "right foot": limb(V, pick(V, -V[:, 2], V[:, 0] > c[0]), c, 0.2), "left foot": limb(V, pick(V, -V[:, 2], V[:, 0] < c[0]), c, 0.2),
         "crown": limb(V, pick(V, V[:, 2]), c, 0.1), "nose": limb(V, pick(V, -V[:, 1]), c, 0.1)}
    return f


def bear():
    V = mesh("bear")  # y up, facing +z, sitting: arms along x, legs forward at the bottom
    c = V.mean(0)
    top = V[:, 1].max()
    mid = (V[:, 1] > c[1] - 0.1) & (V[:, 1] < c[1] + 0.45)
    low = V[:, 1] < c[1] - 0.2
    ears = V[:, 1] > top - 0.35
    f = {"right front leg": limb(V, pick(V, V[:, 0], mid), c), "left front leg": limb(V, pick(V, -V[:, 0], mid), c),
         "right hind leg": limb(V, pick(V, V[:, 0], low), c), "left hind leg": limb(V, pick(V, -V[:, 0], low), c),
         "right ear": limb(V, pick(V, V[:, 1] + V[:, 0], ears & (V[:, 0] > c[0])), c, 0.1),
         "left ear": limb(V, pick(V, V[:, 1] - V[:, 0], ears & (V[:, 0] < c[0])), c, 0.1)}
    head = V[:, 1] > c[1] + 0.5
    f["snout"] = limb(V, pick(V, V[:, 2], head), c, 0.1)
    f["tail"] = limb(V, pick(V, -V[:, 2], low & (np.abs(V[:, 0] - c[0]) < 0.1)), c, 0.1)
    return f


def camel():
    V = mesh("camel")  # y up, head towards +z
    c = V.mean(0)
    front, hind = V[:, 2] > c[2], V[:, 2] < c[2]
    f = {}
    for name, part in (("front", front), ("hind", hind)):
        for side, s in (("right", V[:, 0] > c[0]), ("left", V[:, 0] < c[0])):
            foot = pick(V, -V[:, 1], part & s)
            knee = foot + np.array([0, 0.35 * (c[1] - foot[1]), 0])
            f["%s %s leg" % (side, name)] = [foot.round(6).tolist(), V[np.argmin(np.linalg.norm(V - knee, axis=1))].round(6).tolist()]
    head = V[:, 2] > c[2] + 0.6 * (V[:, 2].max() - c[2])
    f["right ear"] = limb(V, pick(V, V[:, 1] + 0.5 * V[:, 0], head & (V[:, 0] > c[0])), c, 0.1)
    f["left ear"] = limb(V, pick(V, V[:, 1] - 0.5 * V[:, 0], head & (V[:, 0] < c[0])), c, 0.1)
    f["snout"] = limb(V, pick(V, V[:, 2]), c, 0.1)
    f["tail"] = limb(V, pick(V, -V[:, 2]), c, 0.1)
    return f


def write(name, source, target, order):
    features = [{"name": n, "source": {"points": source[n]}, "target": {"points": target[n]}} for n in order]
    path = os.path.join(ROOT, "data", "features", name)
    with open(path, "w") as o:
        o.write('{"features": [\n' + ",\n".join("  " + json.dumps(f) for f in features) + "\n]}\n")
    print("wrote", path)


if __name__ == "__main__":
    h, d = homer(), dino()
    write("homer_dino.json", h, d, ["right hand", "left hand", "right foot", "left foot", "crown", "nose"])
    b, c = bear(), camel()
    c_as_bear = {"right front leg": c["right front leg"], "left front leg": c["left front leg"], "right hind leg": c["right hind leg"],
                 "left hind leg": c["left hind leg"], "right ear": c["right ear"], "left ear": c["left ear"], "snout": c["snout"], "tail": c["tail"]}
    write("bear_camel.json", b, c_as_bear, list(b.keys()))
