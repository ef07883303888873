#!/usr/bin/python3
"""Writes DIR/index.html and DIR/index.md: each figure beside the paper's caption, then Table 1.

Reads DIR/figures.json and DIR/gallery.csv (figures.py) and DIR/table1.csv, DIR/table1.md
(table1.sh); links only files that exist.
"""
import csv
import html
import json
import os
import sys


def main(out):
    figures = json.load(open(os.path.join(out, "figures.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "table1.csv"))))
    h = ["<!doctype html><html><head><meta charset='utf-8'><title>topomap: the paper's figures and Table 1</title>",
         "<style>body{font-family:sans-serif;max-width:1400px;margin:auto}img{max-width:100%;border:1px solid #ddd}"
         "td,th{border:1px solid #ccc;padding:2px 6px}table{border-collapse:collapse}.paper{color:#555}</style></head><body>",
         "<h1>Carner, Jin, Gu, Qin: figures and Table 1 remade by topomap</h1>",
         "<p>Every picture is rendered by POV-Ray from files the topomap command wrote; the stand-in meshes are named in each note.</p>"]
    md = ["# The paper's figures and Table 1, remade by topomap", ""]
    for f in figures:
        h.append("<h2>%s</h2><p class='paper'>Paper: %s</p><p>Ours: %s</p>" % (f["figure"], html.escape(f["paper_caption"]), html.escape(f["ours"])))
        md += ["## %s" % f["figure"], "", "Paper: " + f["paper_caption"], "", "Ours: " + f["ours"], ""]
        if f["file"] and os.path.exists(os.path.join(out, f["file"])):
            h.append("<img src='%s' alt='%s'>" % (f["file"], f["figure"]))
            md += ["![%s](%s)" % (f["figure"], f["file"]), ""]
    h.append("<h2>Table 1</h2><table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(k) for k in rows[0].keys()))
    for r in rows:
        h.append("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(v) for v in r.values()))
    h.append("</table>")
    md += ["## Table 1", "", open(os.path.join(out, "table1.md")).read()]
    gallery = os.path.join(out, "gallery.csv")
    if os.path.exists(gallery):
        g = list(csv.DictReader(open(gallery)))
        h.append("<h2>Overlay stress gallery: certificates</h2><table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(k) for k in g[0].keys()))
        for r in g:
            h.append("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(v) for v in r.values()))
        h.append("</table>")
        md += ["## Overlay stress gallery: certificates", "", "| " + " | ".join(g[0].keys()) + " |", "|" + "---|" * len(g[0])]
        md += ["| " + " | ".join(r.values()) + " |" for r in g]
    h.append("</body></html>")
    open(os.path.join(out, "index.html"), "w").write("\n".join(h) + "\n")
    open(os.path.join(out, "index.md"), "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
