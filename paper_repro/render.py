"""Scenes for POV-Ray (Debian's `povray`): what paper_repro's figures are rendered with.

A figure is one scene: a row of panels side by side under one fixed camera, each panel a shaded
surface with per-vertex colours (the correspondence coding, a transferred texture, a morph) and
polylines drawn as tubes (basis loops, feature curves). Geometry comes from topomap's own files
(ASCII PLY with colours, OFF, OBJ polylines). Everything is deterministic: fixed cameras and
lights, no random sampling (no radiosity, no focal blur), a fixed anti-aliasing threshold.
"""
import os
import shutil
import subprocess

import numpy as np


def read_ply(path):
    """topomap's ASCII PLY: vertices x y z [x2 y2 z2] [red green blue], triangles."""
    with open(path) as f:
        header = []
        while True:
            line = f.readline()
            header.append(line.strip())
            if line.strip() == "end_header":
                break
        nv = nf = 0
        props = []
        element = None
        for h in header:
            w = h.split()
            if w[:1] == ["element"]:
                element = w[1]
                if element == "vertex":
                    nv = int(w[2])
                elif element == "face":
                    nf = int(w[2])
            elif w[:1] == ["property"] and element == "vertex":
                props.append(w[-1])
        data = np.loadtxt(f, max_rows=nv, ndmin=2) if nv else np.zeros((0, len(props)))
        faces = np.loadtxt(f, max_rows=nf, dtype=np.int64, ndmin=2)[:, 1:4] if nf else np.zeros((0, 3), np.int64)
    col = {p: i for i, p in enumerate(props)}
    out = {"V": data[:, [col["x"], col["y"], col["z"]]], "F": faces}
    if "x2" in col:
        out["V2"] = data[:, [col["x2"], col["y2"], col["z2"]]]
    if "red" in col:
        out["rgb"] = data[:, [col["red"], col["green"], col["blue"]]] / 255.0
    return out


def read_off(path):
    """OFF or COFF, one vertex or face per line (counts on the OFF line or the next), triangles."""
    lines = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                lines.append(line)
    head = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    body = lines[1:] if len(lines[0]) > 1 else lines[2:]
    nv, nf = int(head[0]), int(head[1])
    v = np.array([line[:3] for line in body[:nv]], dtype=float).reshape(nv, 3)  # (COFF: colours follow)
    faces = [[int(x) for x in line[1:4]] for line in body[nv:nv + nf]]
    return {"V": v, "F": np.array(faces, dtype=np.int64)}


def read_obj_lines(path):
    """The polylines of an OBJ file (its `l` records), as arrays of points."""
    v, lines = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if w[:1] == ["v"]:
                v.append([float(x) for x in w[1:4]])
            elif w[:1] == ["l"]:
                lines.append([int(x.split("/")[0]) - 1 for x in w[1:]])
    v = np.array(v)
    return [v[idx] for idx in lines]


def vertex_normals(V, F):
    n = np.zeros_like(V)
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    for k in range(3):
        np.add.at(n, F[:, k], fn)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1)


def rotation(azimuth, elevation, roll=0):
    """Turns a mesh so the camera sees it from azimuth/elevation (degrees, about y then x), then rolls the picture (about z)."""
    a, e, r = np.radians(azimuth), np.radians(elevation), np.radians(roll)
    ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rx = np.array([[1, 0, 0], [0, np.cos(e), -np.sin(e)], [0, np.sin(e), np.cos(e)]])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return rz @ rx @ ry


class Panel:
    """One surface (V, F, per-vertex colours or one colour) with tubes, placed in a unit box."""

    def __init__(self, V, F, rgb=None, colour=(0.8, 0.8, 0.8), tubes=(), view=(0, 0), up="y", frame=None):
        self.V, self.F = np.asarray(V, float), np.asarray(F, np.int64)
        self.rgb = None if rgb is None else np.clip(np.asarray(rgb, float), 0, 1)
        self.colour = colour
        self.tubes = list(tubes)  # (points (n x 3), colour, radius as a fraction of the panel's size)
        self.view = view
        self.up = up
        self.frame = frame  # (centre, size) to share one framing between panels (a morph's)

    def placed(self):
        """Vertices and tubes turned to the view and scaled into a box of size 1 about the origin."""
        R = rotation(*self.view)
        if self.up == "z":  # z-up meshes: turn z to y first
            R = R @ np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]])
        centre, size = self.frame if self.frame else (0.5 * (self.V.min(0) + self.V.max(0)), np.ptp(self.V, axis=0).max())
        V = (self.V - centre) / size @ R.T
        tubes = [((np.asarray(p, float) - centre) / size @ R.T, c, r) for p, c, r in self.tubes]
        return V, tubes


def fmt(p):
    return "<%.7g,%.7g,%.7g>" % (p[0], p[1], -p[2])  # POV-Ray is left-handed: flip z


def mesh2(V, F, rgb, colour):
    N = vertex_normals(V, F)
    out = ["mesh2 {", " vertex_vectors { %d," % len(V), ",".join(fmt(p) for p in V), " }",
           " normal_vectors { %d," % len(N), ",".join(fmt(n) for n in N), " }"]
    finish = "finish { ambient 0.12 diffuse 0.8 specular 0.15 roughness 0.05 }"
    if rgb is not None:
        out += [" texture_list { %d," % len(rgb),
                ",".join("texture{pigment{srgb <%.4f,%.4f,%.4f>} %s}" % (c[0], c[1], c[2], finish) for c in rgb), " }",
                " face_indices { %d," % len(F), ",".join("<%d,%d,%d>,%d,%d,%d" % (a, c, b, a, c, b) for a, b, c in F), " }"]
    else:
        # (a, c, b): the z flip turns orientation; keeps normals and faces consistent for POV
        out += [" face_indices { %d," % len(F), ",".join("<%d,%d,%d>" % (a, c, b) for a, b, c in F), " }",
                " texture { pigment { srgb <%.3f,%.3f,%.3f> } %s }" % (*colour, finish)]
    out.append("}")
    return "\n".join(out)


def tube(points, colour, radius):
    parts = []
    for p, q in zip(points[:-1], points[1:]):
        if np.linalg.norm(p - q) > 1e-4 * radius and fmt(p) != fmt(q):  # POV-Ray refuses degenerate cylinders
            parts.append("cylinder{%s,%s,%.5g}" % (fmt(p), fmt(q), radius))
    parts += ["sphere{%s,%.5g}" % (fmt(p), radius) for p in points]
    return "union{%s texture{pigment{srgb <%.3f,%.3f,%.3f>} finish{ambient 0.3 diffuse 0.6 specular 0.3}}}" % (" ".join(parts), *colour)


def scene(panels, aspect):
    """POV-Ray source: panels in a row (spacing 1.15), camera fitted to the row."""
    n = len(panels)
    width = 1.15 * n
    body = []
    for i, p in enumerate(panels):
        V, tubes = p.placed()
        shift = np.array([(i - (n - 1) / 2) * 1.15, 0, 0])
        body.append(mesh2(V + shift, p.F, p.rgb, p.colour))
        for pts, c, r in tubes:
            body.append(tube(pts + shift, c, r))
    # orthographic camera covering the row with a margin
    half_w = 0.5 * max(width, 1.1 * aspect)
    half_h = half_w / aspect
    return "\n".join([
        "#version 3.7;",
        "global_settings { assumed_gamma 1.0 }",
        "background { rgb <1,1,1> }",
        "camera { orthographic location <0,0,-5> look_at <0,0,0> right x*%.5g up y*%.5g }" % (2 * half_w, 2 * half_h),
        "light_source { <-3,4,-6> rgb 0.75 }",
        "light_source { <4,1,-5> rgb 0.45 }",
        "light_source { <0,-3,6> rgb 0.2 shadowless }",
    ] + body) + "\n"


def povray():
    return shutil.which("povray")


def render(panels, png, width, height):
    """Renders the panels into png (width x height); raises RuntimeError with POV-Ray's message."""
    pov = os.path.splitext(png)[0] + ".pov"
    with open(pov, "w") as f:
        f.write(scene(panels, width / height))
    r = subprocess.run([povray(), "-D", "-V", "+Q9", "+A0.2", "+AM1", "+FN8", "+W%d" % width, "+H%d" % height,
                        "+I" + pov, "+O" + png], capture_output=True, text=True)
    if r.returncode != 0 or not os.path.exists(png):
        raise RuntimeError("povray failed on %s: %s" % (pov, r.stderr.strip().splitlines()[-1:] if r.stderr else r.returncode))
    os.remove(pov)
    return png
