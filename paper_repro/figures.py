#!/usr/bin/python3
"""The paper's figures, remade with topomap's own runs and rendered by POV-Ray.

Every panel is read back from files the real `topomap` command wrote (basis, param, map); nothing
is drawn by hand. Stand-in meshes replace the paper's (which are not redistributable); each
figure's note says which. Usage (run.sh calls it):
  figures.py --topomap BIN --out DIR [--quick]
Writes DIR/figN.png per figure and DIR/figures.json (file, caption, stand-ins, size, seconds).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render as R  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = "data"  # paths as table1.sh spells them (main() works from the repository's root)
EXT = "data/external"
FEAT = "data/features"
MORPHS = "0.25,0.5,0.75,0.9"  # every map run writes these (table1.sh too)
EIGHT_VIEW = (0, -90, 90)  # libcgal-demo's eight: seen from above its holes, rolled to lie like the double torus
DEVIL_VIEW = (0, -90)  # mannequin-devil faces -y
LOOP_COLOURS = [(0.85, 0.1, 0.1), (0.1, 0.3, 0.9), (0.1, 0.65, 0.2), (0.95, 0.6, 0.05), (0.6, 0.1, 0.7), (0.05, 0.7, 0.75)]
RED = (0.85, 0.05, 0.05)


class Runner:
    def __init__(self, topomap, work, gallery):
        self.topomap, self.work, self.gallery = topomap, work, gallery

    def run(self, name, *args):
        """topomap ARGS -o WORK/NAME, once: a directory whose .done file holds the same command
        line is reused (table1.sh leaves its map runs so, under the same names)."""
        out = os.path.join(self.work, name)
        line = " ".join(args)
        done = os.path.join(out, ".done")
        if not (os.path.exists(done) and open(done).read().strip() == line):
            extra = ["--morph", MORPHS] if args[0] == "map" else []
            r = subprocess.run([self.topomap, *args, "-o", out, *extra], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError("topomap %s failed: %s" % (line, r.stderr.strip()))
            with open(done, "w") as f:
                f.write(line + "\n")
        return out


def coding(V, ref=None):
    """The command's correspondence colour coding: position normalized to the (reference) box."""
    ref = V if ref is None else ref
    lo, hi = ref.min(0), ref.max(0)
    return (30 + 225 * (V - lo) / np.maximum(hi - lo, 1e-300)) / 255


def checker(V):
    """The command's checkerboard (8 cells across the largest extent) on the source."""
    lo = V.min(0)
    extent = np.ptp(V, axis=0).max()
    parity = np.floor(8 * (V - lo) / extent).astype(int).sum(1) % 2
    return np.where(parity[:, None] == 0, [240 / 255, 240 / 255, 240 / 255], [200 / 255, 40 / 255, 40 / 255])


def ply(d, name):
    return R.read_ply(os.path.join(d, name))


def curves(d, side, mesh, colour=RED, radius=0.006):
    """Feature curves of a map's report as tubes on its source or target mesh."""
    report = json.load(open(os.path.join(d, "report.json")))
    out = []
    for c in report.get("feature_curves_list", []):
        idx = c[side + "_vertices"]
        if len(idx) > 1:
            out.append((mesh["V"][idx], colour, radius))
        elif len(idx) == 1:  # a point feature: a short blob
            p = mesh["V"][idx[0]]
            out.append((np.array([p, p + 1e-6]), colour, 3 * radius))
    return out


def fig1(run):
    d = run.run("cow_bull", "map", f"{EXT}/cow.off", f"{EXT}/bull.off", "--features", f"{FEAT}/cow_bull.json")
    s, t = ply(d, "source_colored.ply"), ply(d, "target_colored.ply")
    m = ply(d, "morph_0.5.ply")
    panels = [R.Panel(s["V"], s["F"], s["rgb"], tubes=curves(d, "source", s)),
              R.Panel(t["V"], t["F"], t["rgb"], tubes=curves(d, "target", t)),
              R.Panel(m["V"], m["F"], m["rgb"])]
    # Two homotopy classes with the features aligned in both: tau = 0 and tau = a half turn.
    for k in ("0", "2"):
        e = run.run("torus_elk_features_r" + k, "map", f"{DATA}/torus.off", f"{EXT}/elk.off", "--features", f"{FEAT}/torus_elk.json", "--rotate", k)
        te = ply(e, "target_colored.ply")
        panels.append(R.Panel(te["V"], te["F"], te["rgb"], tubes=curves(e, "target", te)))
    return panels, \
        "Lizard-Horse stand-in: cow onto bull (libcgal-demo), eight feature curves (red) aligned exactly; colour coding of corresponding " \
        "regions and the 50% morph. Different homotopy types with features: genus-0 feature maps have no polygon rotation here, so the " \
        "last two panels show the torus onto libcgal-demo's elk with its two features (red), coloured through the map, with the " \
        "polygon unturned (--rotate 0) and turned by pi (--rotate 2: f* = -I); both certified with the features aligned."


def two_classes(run, fig):
    a, b = f"{DATA}/double_torus.off", f"{EXT}/eight.off"
    d0 = run.run("double_torus_eight", "map", a, b)
    d1 = run.run("dt_eight_r1", "map", a, b, "--rotate", "1")
    s = ply(d0, "source_colored.ply")
    panels = [R.Panel(s["V"], s["F"], s["rgb"], view=(0, -30))]
    for d in (d0, d1):
        t = ply(d, "target_colored.ply")
        panels.append(R.Panel(t["V"], t["F"], t["rgb"], view=EIGHT_VIEW))
        if fig == 2:
            m = ply(d, "morph_0.25.ply")
            panels.append(R.Panel(m["V"], m["F"], m["rgb"], view=(0, -30)))
    what = "with 25% morphs after each" if fig == 2 else ""
    return panels, ("2H-Torus-Vase stand-in: the double torus onto libcgal-demo's eight (a genus-2 vase-like solid), two homotopy classes by "
                    "colour coding %s: bases 0/0 (handles right to right) and --rotate 1 (right to left, left to right)." % what)


def fig3(run):
    d = run.run("dt_bases", "basis", f"{DATA}/double_torus.off", "--count", "4")
    mesh = R.read_off(os.path.join(d, "mesh.off"))
    with open(os.path.join(d, "basis.json")) as f:
        j = json.load(f)
    bases, generators = j["bases"], j["generators"]

    def panel(obj):
        loops = R.read_obj_lines(os.path.join(d, obj))
        tubes = [(p, LOOP_COLOURS[i % len(LOOP_COLOURS)], 0.008) for i, p in enumerate(loops)]
        return R.Panel(mesh["V"], mesh["F"], colour=(0.85, 0.85, 0.8), tubes=tubes, view=(0, -35))

    # (c): the first basis whose routed system needed cut-and-paste moves (its word is not the
    # canonical one); (d): the tree-cotree generators, a basis of H1 whose loops share edges.
    moved = [k for k, b in enumerate(bases) if not b["initial_canonical"]]
    if not moved:
        raise RuntimeError("fig3: every basis' initial system was canonical already; no non-canonical system to show")
    k = moved[0]
    return [panel("basis_0.obj"), panel("basis_1.obj"), panel("initial_%d.obj" % k), panel("generators.obj")], (
        "Homology bases of the double torus (topomap basis --count 4), loops in red, blue, green, orange. "
        "(a), (b): two canonical bases a1 b1 a2 b2 through one base vertex. (c): basis %d's initial system, "
        "four simple loops through the base that cut the surface into one disk whose boundary reads %s, "
        "not the canonical word (cut-and-paste moves make basis %d from it). (d): the tree-cotree generators "
        "through the base, a basis of H1 whose loops run along shared tree edges (intersection matrix %s)."
        % (k, word_text(bases[k]["initial_word"]), k, json.dumps(generators["intersection_matrix"])))


def word_text(word):
    """A boundary word as topology::to_string writes it ("1 2 -1 ...") in letters l1 l2 l1^-1 ..."""
    return " ".join(("l%s" % x) if not x.startswith("-") else ("l%s^-1" % x[1:]) for x in word.split())


def disk_panels(d):
    """A param run: its surface, the cut disk on the plane (disk_uv.off), and per disk vertex the
    colour of its point on the surface (the disk's 3-D positions, disk.obj, coded like the surface)."""
    surf = R.read_off(os.path.join(d, "surface.off"))
    verts = []
    with open(os.path.join(d, "disk.obj")) as f:
        for line in f:
            w = line.split()
            if w[:1] == ["v"]:
                verts.append([float(x) for x in w[1:4]])
    uv = R.read_off(os.path.join(d, "disk_uv.off"))
    return surf, uv, coding(np.array(verts), surf["V"])


def fig4(run):
    d = run.run("dt_param", "param", f"{DATA}/double_torus.off")
    b = run.run("dt_bases", "basis", f"{DATA}/double_torus.off", "--count", "4")  # (basis 0 of fig3)
    surf, uv, colours = disk_panels(d)
    mesh = R.read_off(os.path.join(b, "mesh.off"))
    loops = R.read_obj_lines(os.path.join(b, "basis_0.obj"))
    tubes = [(p, LOOP_COLOURS[i], 0.008) for i, p in enumerate(loops)]
    return [R.Panel(mesh["V"], mesh["F"], colour=(0.85, 0.85, 0.8), tubes=tubes, view=(0, -35)),
            R.Panel(surf["V"], surf["F"], coding(surf["V"]), view=(0, -35)),
            R.Panel(uv["V"], uv["F"], colours)], \
        ("The canonical fundamental domain of the double torus: the surface with its canonical basis a1 b1 a2 b2 (steps 1-4: topomap basis), "
         "the surface coloured by position, and the sliced disk's harmonic map onto the regular octagon (step 5: topomap param), "
         "each disk vertex coloured as its surface point.")


def fig5(run):
    d = run.run("torus_param", "param", f"{DATA}/torus.off")
    surf, uv, colours = disk_panels(d)
    V, F = uv["V"], uv["F"]
    lo, hi = V.min(0), V.max(0)
    step = hi - lo
    tiles_v, tiles_f, tiles_c = [], [], []
    for i in range(-1, 2):
        for j in range(-1, 2):
            tiles_f.append(F + len(tiles_v) * len(V))
            tiles_v.append(V + np.array([i * step[0], j * step[1], 0]))
            tiles_c.append(colours * (0.8 if (i + j) % 2 else 1.0))
    return [R.Panel(surf["V"], surf["F"], coding(surf["V"]), view=(0, -40)),
            R.Panel(np.vstack(tiles_v), np.vstack(tiles_f), np.vstack(tiles_c))], \
        ("The universal cover of the torus tiled from nine copies of its canonical fundamental domain (topomap param on data/torus.off: "
         "the unit square), each vertex coloured by its point on the torus (left); alternate tiles are darkened. The coding repeats "
         "with the deck translations a and b.")


def fig6(run):
    a, b = f"{DATA}/double_torus.off", f"{EXT}/eight.off"
    panels = []
    for mesh, view in ((a, (0, -35)), (b, EIGHT_VIEW)):
        name = os.path.basename(mesh)[:-4]
        bd = run.run(name + "_basis", "basis", mesh)
        pd = run.run(name + "_param", "param", mesh)
        m = R.read_off(os.path.join(bd, "mesh.off"))
        loops = R.read_obj_lines(os.path.join(bd, "basis_0.obj"))
        surf, uv, colours = disk_panels(pd)
        panels.append((R.Panel(m["V"], m["F"], colour=(0.85, 0.85, 0.8), tubes=[(p, LOOP_COLOURS[i], 0.008) for i, p in enumerate(loops)], view=view),
                       R.Panel(uv["V"], uv["F"], colours)))
    d = run.run("double_torus_eight", "map", a, b)
    meta = ply(d, "metamesh.ply")
    t = ply(d, "target_colored.ply")
    return [panels[0][0], panels[0][1], panels[1][1], panels[1][0],
            R.Panel(t["V"], t["F"], t["rgb"], view=EIGHT_VIEW), R.Panel(meta["V2"], meta["F"], meta["rgb"], view=EIGHT_VIEW)], \
        ("The pipeline on the double torus and libcgal-demo's eight: each surface with its canonical basis (topomap basis), each cut open "
         "and mapped harmonically onto the regular octagon (topomap param; colours: position on the own surface), and the map's result "
         "(topomap map): the eight coloured through the map by the double torus's coding, and the meta-mesh, the overlay of both "
         "connectivities, placed on the eight. The map itself starts from relaxed octagon embeddings, not from these harmonic ones.")


def fig8(run):
    a, b = f"{DATA}/torus.off", f"{DATA}/bumpy_torus.off"
    d0 = run.run("torus_bumpy_r0", "map", a, b)
    d1 = run.run("torus_bumpy_r1", "map", a, b, "--rotate", "1")
    dh = run.run("torus_bumpy_shear", "map", a, b, "--homology", "[[1,-1],[0,1]]")  # f*(a + b) = a, f*(b) = b
    s = ply(d0, "source_colored.ply")
    k = run.run("knot1_torus", "map", f"{EXT}/knot1.off", a)
    morph = ply(k, "morph_0.9.ply")
    panels = [R.Panel(s["V"], s["F"], checker(s["V"]), view=(0, -50))]
    for d in (dh, d0, d1):
        t = ply(d, "transfer.ply")
        panels.append(R.Panel(t["V"], t["F"], t["rgb"], view=(0, -50)))
    panels.append(R.Panel(morph["V"], morph["F"], morph["rgb"], view=(0, -30)))
    return panels, ("Torus onto a bumpy torus with the source's checkerboard carried over: the texture (left); a + b to a and b to b "
                    "(--homology [[1,-1],[0,1]]: the paper's (a), (b)); a to a and b to b (bases 0/0); "
                    "a to b and b to -a (--rotate 1, a quarter turn of the square); right: libcgal-demo's knot1 (genus 1, the teapot's stand-in) "
                    "onto the torus, 90% of the way in the morph.")


def fig10(run):
    d = run.run("mannequin-devil_nefertiti", "map", f"{EXT}/mannequin-devil.off", f"{EXT}/nefertiti.off", "--features", f"{FEAT}/devil_nefertiti_curves.json")
    s, t = ply(d, "source_colored.ply"), ply(d, "target_colored.ply")
    m, x = ply(d, "morph_0.5.ply"), ply(d, "transfer.ply")
    blue = (0.1, 0.25, 0.9)
    return [R.Panel(s["V"], s["F"], s["rgb"], tubes=curves(d, "source", s, blue), view=DEVIL_VIEW),
            R.Panel(t["V"], t["F"], t["rgb"], tubes=curves(d, "target", t, blue)),
            R.Panel(m["V"], m["F"], m["rgb"], view=(0, -45)),
            R.Panel(x["V"], x["F"], x["rgb"])], \
        ("Face1-Face2 stand-in: libcgal-demo's mannequin-devil onto nefertiti, two discs with one boundary each and four feature curves "
         "(blue): colour coding on both, the 50% morph, and the source's checkerboard transferred to the target.")


def feature_pair(run, name, a, b, file, views, colour=RED):
    d = run.run(name, "map", f"{EXT}/{a}.off", f"{EXT}/{b}.off", "--features", f"{FEAT}/{file}")
    s, t, m = ply(d, "source_colored.ply"), ply(d, "target_colored.ply"), ply(d, "morph_0.5.ply")
    return [R.Panel(s["V"], s["F"], s["rgb"], tubes=curves(d, "source", s, colour), view=views[0]),
            R.Panel(t["V"], t["F"], t["rgb"], tubes=curves(d, "target", t, colour), view=views[1]),
            R.Panel(m["V"], m["F"], m["rgb"], view=views[2])]


def fig7(run):
    return feature_pair(run, "homer_dino", "homer", "dino", "homer_dino.json", [(0, 0), (0, -90), (0, -45)]), \
        ("Dirk-Skull stand-in: libcgal-demo's homer onto its dino (4,930 and 3,916 vertices against the paper's 4,322 and 5,002), six feature "
         "curves placed on hands, feet, crown and nose (data/features/homer_dino.json, paper_repro/place_features.py): colour coding on both "
         "and the 50% morph; g' = 5 as in the paper.")


def fig11(run):
    return feature_pair(run, "bear_camel", "bear", "camel", "bear_camel.json", [(0, 0), (90, 0), (45, 0)]), \
        ("Bunny-Gargoyle stand-in: libcgal-demo's bear onto its camel (13,826 and 9,770 vertices against the paper's 12,502 and 10,002), "
         "eight feature curves (four legs, ears, snout, tail; data/features/bear_camel.json): colour coding of corresponding regions and "
         "the 50% morph; g' = 7 as in the paper.")


def gallery(run):
    """The overlay stress cases (overlay_gallery), each a flat picture: A's edges blue, B's red,
    pieces of both purple, on a grey backdrop of A's triangles."""
    data = os.path.join(run.work, "overlay_gallery.json")
    r = subprocess.run([run.gallery, data], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("overlay_gallery failed: " + r.stderr.strip())
    cases = json.load(open(data))
    colour = {"a": (0.1, 0.3, 0.95), "b": (0.9, 0.1, 0.1), "both": (0.55, 0.1, 0.65)}
    panels, rows = [], []
    for c in cases:
        V = np.array([p + [0.0] for p in c["meta_vertices"]])
        A = np.array([p + [0.0] for p in c["a"]["points"]])
        size = np.ptp(A, axis=0).max()
        frame = (0.5 * (A.min(0) + A.max(0)), size)
        tubes = [(V[[e[0], e[1]]], colour[e[2]], 0.006) for e in c["meta_edges"] if e[2] in colour]  # (radius: of the panel)
        grey = np.array([[0.96, 0.96, 0.96]] * len(A))
        panels.append(R.Panel(A - [0, 0, 0.02 * size], c["a"]["triangles"], grey, tubes=tubes, frame=frame))
        k = c["kinds"]
        rows.append({"case": c["name"], "what": c["what"], "meta_vertices": len(V), "meta_edges": len(c["meta_edges"]), "faces": c["faces"],
                     "crossings": k.get("crossing", 0), "shared": k.get("both", 0),
                     "on_edges": k.get("a_vertex_on_b_edge", 0) + k.get("b_vertex_on_a_edge", 0),
                     "in_faces": k.get("a_vertex_in_b_face", 0) + k.get("b_vertex_in_a_face", 0),
                     "euler": c["certificate"]["euler_characteristic"], "certified": c["certificate"]["valid"]})
    with open(os.path.join(os.path.dirname(run.work), "gallery.csv"), "w") as o:
        o.write(",".join(rows[0].keys()) + "\n")
        for row in rows:
            o.write(",".join('"%s"' % v if isinstance(v, str) else str(v).lower() if isinstance(v, bool) else str(v) for v in row.values()) + "\n")
    return panels, ("The exact overlay on its stress cases (paper_repro/overlay_gallery, the overlay tests' fixtures): " +
                    "; ".join("%s: %s" % (c["name"], c["what"]) for c in cases) +
                    ". Blue: pieces of A's edges, red: of B's, purple: of both; the certificate of each is in gallery.csv.")


def morph_strip(run):
    d = run.run("cow_bull", "map", f"{EXT}/cow.off", f"{EXT}/bull.off", "--features", f"{FEAT}/cow_bull.json")
    meta = ply(d, "metamesh.ply")
    frames = [meta["V"]] + [ply(d, "morph_%s.ply" % t)["V"] for t in ("0.25", "0.5", "0.75")] + [meta["V2"]]
    # one framing for every frame: the box around source and target together
    both = np.vstack([meta["V"], meta["V2"]])
    frame = (0.5 * (both.min(0) + both.max(0)), np.ptp(both, axis=0).max())
    return [R.Panel(V, meta["F"], meta["rgb"], frame=frame) for V in frames], \
        ("A morph sequence (not a figure of the paper): the cow -> bull meta-mesh at t = 0, 0.25, 0.5, 0.75, 1 (metamesh.ply and the "
         "command's morph_T.ply), coloured by the cow's coding, all frames under one framing.")


FIGURES = {
    "fig1": (fig1, "Figure 1: Surface mapping between horse and lizard, guided by eight user-specified feature curves; mappings of different homotopy type."),
    "fig2": (lambda run: two_classes(run, 2), "Figure 2: Two homotopy classes of mappings between the vase and the two-hole torus by color coding; (a) and (c) are 25% morphs."),
    "fig3": (fig3, "Figure 3: Several homology basis curve sets for the two-hole torus. (a) and (b) have canonical homology bases, producing a regular cut graph. (c) and (d) show homology bases that are non-canonical."),
    "fig4": (fig4, "Figure 4: Procedure for computing a canonical fundamental domain M*."),
    "fig5": (fig5, "Figure 5: The universal covering space formed by copies of the canonical fundamental domain of a torus."),
    "fig6": (fig6, "Figure 6: An overview of the surface mapping process: cut open along a common set of curves, parameterized over M*, the mapping extracted from the overlaid meshes."),
    "fig7": (fig7, "Figure 7: The skull model mapped to Dirk's head; features are mapped."),
    "fig8": (fig8, "Figure 8: a+b matched with a and b with b; texture used; a to a, b to b; a to b and b to a; torus and teapot morph (10% torus, 90% teapot)."),
    "fig9": (lambda run: two_classes(run, 9), "Figure 9: Two different homotopy classes of mappings between the vase and the two-hole torus."),
    "fig10": (fig10, "Figure 10: Two face meshes with one boundary each, four features (blue); 50% morph; color transfer."),
    "morph": (morph_strip, "(Not in the paper.) A morph sequence as an image strip."),
    "gallery": (gallery, "(Not in the paper.) The degenerate-overlay stress gallery: planar overlays with shared vertices, collinear runs, shifted grids, extreme scales."),
    "fig11": (fig11, "Figure 11: Mapping between Stanford bunny and a gargoyle, guided by eight user-specified features (red curves); 50% morph."),
}
def main():
    p = argparse.ArgumentParser()
    p.add_argument("--topomap", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--only", nargs="*")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    topomap, out = os.path.abspath(args.topomap), os.path.abspath(args.out)
    os.chdir(ROOT)
    args.out = out
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    run = Runner(topomap, os.path.join(out, "runs"), os.path.join(os.path.dirname(topomap), "paper_repro", "overlay_gallery"))
    height = 240 if args.quick else 720
    listing = []
    for name, (make, caption) in FIGURES.items():
        if args.only and name not in args.only:
            continue
        t0 = time.monotonic()
        panels, note = make(run)
        width = int(height * 1.05 * len(panels))
        png = R.render(panels, os.path.join(args.out, name + ".png"), width, height)
        listing.append({"figure": name, "file": os.path.basename(png), "paper_caption": caption, "ours": note,
                        "width": width, "height": height, "seconds": round(time.monotonic() - t0, 2)})
        print("%-6s %4dx%-4d %6.1f s  %s" % (name, width, height, time.monotonic() - t0, png), flush=True)
    with open(os.path.join(args.out, "figures.json"), "w") as f:
        json.dump(listing, f, indent=1)


if __name__ == "__main__":
    main()
