"""Tests of the Python module `topomap` (run by CTest as test_python with Debian's /usr/bin/python3).

PYTHONPATH points at build/python; TOPOMAP_DATA_DIR, TOPOMAP_EXTERNAL_DATA_DIR and TOPOMAP_BINARY
come from CTest.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import topomap

DATA = os.environ["TOPOMAP_DATA_DIR"]
EXTERNAL = os.environ["TOPOMAP_EXTERNAL_DATA_DIR"]
BINARY = os.environ["TOPOMAP_BINARY"]


def read_off(path):
    """A minimal OFF reader of our own (triangles only), to get arrays independently of topomap."""
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0]
            tokens += line.split()
    assert tokens[0] == "OFF"
    nv, nf = int(tokens[1]), int(tokens[2])
    at = 4
    v = np.array(tokens[at:at + 3 * nv], dtype=float).reshape(nv, 3)
    at += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tokens[at])
        faces.append([int(x) for x in tokens[at + 1:at + 1 + n]])
        at += 1 + n
    return v, np.array(faces, dtype=np.int64)


TETRA_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)


def test_info_on_arrays_and_files():
    d = topomap.info(TETRA_V, TETRA_F)
    assert d["valid"] and d["vertices"] == 4 and d["faces"] == 4 and d["genus"] == 0 and d["euler_characteristic"] == 2
    t = topomap.info(os.path.join(DATA, "torus.off"))
    assert t["valid"] and t["genus"] == 1
    # an invalid mesh is described, not raised: the same errors as `topomap info --json`
    bad = topomap.info(TETRA_V, np.array([[0, 2, 1], [0, 1, 7]]))
    assert not bad["valid"] and bad["genus"] is None and "uses vertex 7" in json.dumps(bad["errors"])
    assert topomap.info(TETRA_V, TETRA_F[:3])["boundaries"] == 1  # a tetrahedron without a face: a disc
    cli = json.loads(subprocess.run([BINARY, "info", "--json", os.path.join(DATA, "torus.off")], capture_output=True, text=True, check=True).stdout)
    for key in ("vertices", "edges", "faces", "components", "euler_characteristic", "genus", "valid"):
        assert t[key] == cli[key], key


@pytest.mark.parametrize("v, f, message", [
    (TETRA_V[:, :2], TETRA_F, "V must be an array of shape (n, 3)"),
    (TETRA_V, TETRA_F.astype(float), "F must hold integers"),
    (TETRA_V, TETRA_F[:, :2], "F must be an integer array of shape (m, 3)"),
    (TETRA_V, np.array([[0, 1, -1]]), "which is negative"),
    (TETRA_V, np.array([[0, 2, 1], [0, 1, 7], [0, 3, 2], [1, 2, 3]]), "uses vertex 7 but there are 4 vertices"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.nan]]), TETRA_F, "non-finite"),
    (np.array([["a", "b", "c"]] * 4), TETRA_F, "V must hold numbers"),
])
def test_bad_arrays_raise_value_error_with_one_line(v, f, message):
    with pytest.raises(ValueError) as e:
        topomap.map(v, f, TETRA_V, TETRA_F)
    assert message in str(e.value)
    assert "\n" not in str(e.value)


def test_non_manifold_and_genus_mismatch_are_refused():
    # three triangles on one edge
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    f = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ValueError, match="shared by 3 faces"):
        topomap.map(v, f, TETRA_V, TETRA_F)
    with pytest.raises(ValueError, match="genus 1 differs"):
        topomap.map(TETRA_V, TETRA_F, os.path.join(DATA, "torus.off"), None)
    with pytest.raises(ValueError, match="not symplectic"):
        topomap.map(os.path.join(DATA, "torus.off"), None, os.path.join(DATA, "torus.off"), None, homology=[[1, 1], [1, 1]])


def test_fortran_order_and_strided_arrays_are_accepted():
    v, f = read_off(os.path.join(DATA, "torus.off"))
    a = topomap.info(v, f)
    b = topomap.info(np.asfortranarray(v), np.asfortranarray(f))
    wide = np.zeros((v.shape[0], 6))
    wide[:, ::2] = v  # a strided view
    c = topomap.info(wide[:, ::2], f.astype(np.uint32))
    assert a == b == c


def test_map_agrees_with_the_command(tmp_path):
    torus = os.path.join(DATA, "torus.off")
    m = topomap.map(torus, None, torus, None, rotate=1)
    subprocess.run([BINARY, "map", torus, torus, "--rotate", "1", "-o", str(tmp_path)], check=True, capture_output=True)
    report = json.load(open(tmp_path / "report.json"))
    assert m.certificate["valid"] and report["certificate"]["valid"]
    assert m.source_positions.shape == (report["metamesh"]["vertices"], 3)
    assert m.faces.shape == (report["metamesh"]["faces"], 3)
    assert m.f_star == report["homology_matrix_measured"] == m.f_star_predicted
    assert m.distortion["symmetric_dirichlet"]["mean"] == pytest.approx(report["distortion"]["symmetric_dirichlet"]["mean"], rel=1e-12)
    # the same arrays give the same map
    v, f = read_off(torus)
    again = topomap.map(v, f, v, f, rotate=1)
    assert np.array_equal(again.target_positions, m.target_positions)


def test_transfer_of_a_linear_function_is_exact_and_morph_interpolates():
    v, f = read_off(os.path.join(DATA, "bumpy_torus.off"))
    m = topomap.map(v, f, v, f)
    # x, y, z of the source carried to the target: each target vertex's place on the source,
    # exactly what the meta-mesh says (values are linear inside each source triangle)
    carried = m.transfer(v)
    expected = m.source_positions[m.target_vertex]
    assert np.abs(carried - expected).max() <= 1e-9 * np.ptp(v, axis=0).max()
    assert m.transfer(v[:, 0]).shape == (v.shape[0],)
    with pytest.raises(ValueError, match="one value"):
        m.transfer(v[:10])
    assert np.allclose(m.morph(0.0), m.source_positions) and np.allclose(m.morph(1.0), m.target_positions)
    # every target vertex is a meta-vertex at its own place
    assert np.abs(m.target_positions[m.target_vertex] - v).max() <= 1e-9 * np.ptp(v, axis=0).max()


def test_features_as_python_structures():
    sphere = os.path.join(EXTERNAL, "sphere966.off")
    features = {"features": [{"name": "north", "source": {"vertices": [0]}, "target": {"vertices": [10]}}]}
    m = topomap.map(sphere, None, sphere, None, features=features)
    assert m.certificate["features_aligned"] and m.certificate["valid"] and m.relaxed
    assert m.source_vertex[0] == m.target_vertex[10]
    with pytest.raises(ValueError, match="vertex 99999 is not a vertex of the mesh"):
        topomap.map(sphere, None, sphere, None, features={"features": [{"source": {"vertices": [99999]}, "target": {"vertices": [0]}}]})


def test_landmarks_as_arrays_or_python_structures(tmp_path):
    torus, bumpy = os.path.join(DATA, "torus.off"), os.path.join(DATA, "bumpy_torus.off")
    pairs = np.array([[0, 0], [900, 1500], [1800, 2500]])
    m = topomap.map(torus, None, bumpy, None, homotopy="auto", landmarks=pairs)
    assert m.certificate["valid"] and m.landmark_error.shape == (3,)
    # each error is the image of the source landmark against the target landmark, over the target's diagonal
    vb, _ = read_off(bumpy)
    image = m.target_positions[m.source_vertex[pairs[:, 0]]]
    expected = np.linalg.norm(image - vb[pairs[:, 1]], axis=1) / np.linalg.norm(np.ptp(vb, axis=0))
    assert np.allclose(m.landmark_error, expected, rtol=1e-9, atol=1e-12)
    # the file's structure gives the same map; the report and verify see the landmarks
    as_dict = {"landmarks": [{"source": {"vertices": [int(a)]}, "target": {"vertices": [int(b)]}} for a, b in pairs]}
    same = topomap.map(torus, None, bumpy, None, homotopy="auto", landmarks=as_dict)
    assert np.array_equal(same.target_positions, m.target_positions)
    m.save(str(tmp_path / "out"), morph=[0.5])
    report = json.load(open(tmp_path / "out" / "report.json"))
    assert report["landmarks"]["count"] == 3 and "path" not in report["landmarks"]
    out = subprocess.run([BINARY, "verify", str(tmp_path / "out")], capture_output=True, text=True)
    assert out.returncode == 0 and "every landmark's error recomputed" in out.stdout, out.stdout + out.stderr
    with pytest.raises(ValueError, match="vertex 99999 is not a vertex of the mesh"):
        topomap.map(torus, None, bumpy, None, landmarks=[[99999, 0]])
    with pytest.raises(ValueError, match="row 0 is not two"):
        topomap.map(torus, None, bumpy, None, landmarks=[[1, 2, 3]])
    with pytest.raises(ValueError, match="landmark list is empty"):
        topomap.map(torus, None, bumpy, None, landmarks={"landmarks": []})


def test_the_gil_is_released_while_a_map_computes():
    torus = os.path.join(DATA, "bumpy_torus.off")
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    topomap.map(torus, None, torus, None)
    elapsed = time.monotonic() - start
    done.set()
    t.join()
    during = [x for x in ticks if start < x < start + elapsed]
    assert elapsed > 0.2
    assert len(during) >= 0.5 * elapsed / 0.005 * 0.5, f"{len(during)} ticks in {elapsed:.2f} s"


def test_examples_run(tmp_path):
    here = os.path.join(os.path.dirname(__file__), "..", "..", "src", "python", "examples")
    env = dict(os.environ)
    out = subprocess.run([os.environ.get("TOPOMAP_PYTHON", "/usr/bin/python3"), os.path.join(here, "transfer_colours.py"),
                          os.path.join(DATA, "bumpy_torus.off"), os.path.join(DATA, "torus.off"), str(tmp_path / "colours.ply")],
                         capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "colours.ply").read_text().startswith("ply")
    folder = tmp_path / "scans"
    folder.mkdir()
    for name in ("a.off", "b.off"):
        (folder / name).write_text(open(os.path.join(DATA, "bumpy_torus.off")).read())
    out = subprocess.run([os.environ.get("TOPOMAP_PYTHON", "/usr/bin/python3"), os.path.join(here, "batch_map.py"),
                          os.path.join(DATA, "torus.off"), str(folder), str(tmp_path / "maps")], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    summary = json.load(open(tmp_path / "maps" / "summary.json"))
    assert len(summary) == 2 and all(s["valid"] for s in summary)


def test_basis_and_param_agree_with_the_commands(tmp_path):
    mesh = os.path.join(DATA, "double_torus.off")
    b = topomap.basis(mesh, count=2)
    subprocess.run([BINARY, "basis", mesh, "--count", "2", "-o", str(tmp_path / "b")], check=True, capture_output=True)
    cli = json.load(open(tmp_path / "b" / "basis.json"))
    assert b["genus"] == 2 and len(b["bases"]) == 2
    assert [x["loops"] for x in b["bases"]] == [x["loops"] for x in cli["bases"]]
    assert b["bases"][0]["intersection_matrix"] == [[0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1], [0, 0, -1, 0]]
    assert b["V"].shape == (cli["vertices"], 3)
    # every loop is a closed edge walk of the returned mesh
    edges = {tuple(sorted(e)) for f in b["F"] for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    for loop in b["bases"][1]["loops"]:
        assert loop[0] == loop[-1] == b["base_vertex"]
        assert all(tuple(sorted((p, q))) in edges for p, q in zip(loop, loop[1:]))
    p = topomap.param(mesh, basis=1)
    assert p["certificate"]["valid"]
    assert len(p["corners"]) == 8 and sorted(p["letters"]) == [-4, -3, -2, -1, 1, 2, 3, 4]
    uv, f = p["UV"], p["F"]
    # every triangle counter-clockwise, areas adding up to the octagon's
    a = uv[f[:, 1]] - uv[f[:, 0]]
    c = uv[f[:, 2]] - uv[f[:, 0]]
    cross = a[:, 0] * c[:, 1] - a[:, 1] * c[:, 0]
    assert (cross > 0).all()
    corners = np.array(p["corners"])
    octagon = 0.5 * np.sum(corners[:, 0] * np.roll(corners[:, 1], -1) - np.roll(corners[:, 0], -1) * corners[:, 1])
    assert 0.5 * cross.sum() == pytest.approx(octagon, rel=1e-9)
    assert p["to_surface"].max() < len(p["surface_V"])
    with pytest.raises(ValueError, match="genus >= 1"):
        topomap.basis(TETRA_V, TETRA_F)


def test_meta_faces_located_on_both_inputs_exactly():
    # source and target given as arrays and as a file; face rows as listed (Surface_mesh starts
    # some faces at another corner: the weights must follow F's rows, not its cycles)
    v, f = read_off(os.path.join(DATA, "bumpy_torus.off"))
    vt, ft = read_off(os.path.join(DATA, "torus.off"))
    m = topomap.map(v, f, os.path.join(DATA, "torus.off"), None)
    scale = np.ptp(v, axis=0).max()
    for (faces, weights), (V, F), positions in ((m.source_faces, (v, f), m.source_positions),
                                                (m.target_faces, (vt, ft), m.target_positions)):
        assert faces.shape == (m.faces.shape[0],) and weights.shape == (m.faces.shape[0], 3, 3)
        assert np.allclose(weights.sum(axis=2), 1) and weights.min() > -1e-9
        rebuilt = np.einsum("mkj,mjd->mkd", weights, V[F[faces]])
        assert np.abs(rebuilt - positions[m.faces]).max() <= 1e-9 * scale
    # every source vertex lands where its meta-vertex is on the target, as positions or as (face, weights)
    tf, tw = m.locate_on_target(v)
    assert np.abs(np.einsum("nj,njd->nd", tw, vt[ft[tf]]) - m.target_positions[m.source_vertex]).max() <= 1e-9 * scale
    rows = np.arange(len(f))
    centroid = np.full((len(f), 3), 1 / 3)
    tf, tw = m.locate_on_target(rows, centroid)
    by_position = m.locate_on_target(v[f].mean(axis=1))
    assert np.abs(np.einsum("nj,njd->nd", tw, vt[ft[tf]]) - np.einsum("nj,njd->nd", by_position[1], vt[ft[by_position[0]]])).max() <= 1e-9 * scale
    with pytest.raises(ValueError, match="not a face of the source"):
        m.locate_on_target(np.array([len(f)]), centroid[:1])
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        m.locate_on_target(v[:, :2])


def test_transfer_back_of_a_linear_function_is_exact():
    v, f = read_off(os.path.join(DATA, "bumpy_torus.off"))
    vt, ft = read_off(os.path.join(DATA, "torus.off"))
    m = topomap.map(v, f, vt, ft)
    back = m.transfer_back(vt)  # the target's coordinates, read at each source vertex's image
    assert np.abs(back - m.target_positions[m.source_vertex]).max() <= 1e-9 * np.ptp(vt, axis=0).max()
    assert m.transfer_back(vt[:, 2]).shape == (v.shape[0],)
    with pytest.raises(ValueError, match="per target vertex"):
        m.transfer_back(v[:5])


def test_positions_are_views_of_the_map_not_copies():
    m = topomap.map(os.path.join(DATA, "torus.off"), None, os.path.join(DATA, "torus.off"), None)
    a, b = m.source_positions, m.source_positions
    assert np.shares_memory(a, b) and np.shares_memory(m.target_positions, m.target_positions)
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    # what the Map reads itself (the meta-face locations, the faces) cannot be changed either
    faces, weights = m.target_faces
    for x in (faces, weights, m.faces, m.target_positions):
        with pytest.raises(ValueError):
            x[0] = 0
    del m  # the arrays keep the map alive
    assert np.isfinite(a).all() and np.isfinite(b).all()


def test_save_writes_the_command_files_and_verify_accepts_them(tmp_path):
    v, f = read_off(os.path.join(DATA, "bumpy_torus.off"))
    torus = os.path.join(DATA, "torus.off")
    m = topomap.map(v, f, torus, None, rotate=1)
    m.save(str(tmp_path / "arrays"), morph=[0.5])
    for name in ("report.json", "metamesh.ply", "source_colored.ply", "target_colored.ply", "transfer.ply", "morph_0.5.ply", "source.off"):
        assert (tmp_path / "arrays" / name).exists(), name
    assert not (tmp_path / "arrays" / "target.off").exists()  # the target was a file: named, not copied
    report = json.load(open(tmp_path / "arrays" / "report.json"))
    assert report["source"]["path"].endswith("source.off") and report["target"]["path"] == torus
    assert report["metamesh"]["vertices"] == m.source_positions.shape[0] and report["homology_matrix_measured"] == m.f_star
    out = subprocess.run([BINARY, "verify", str(tmp_path / "arrays")], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip().endswith("verified"), out.stdout + out.stderr
    # nothing the user passed in is overwritten
    (tmp_path / "in").mkdir()
    theirs = tmp_path / "in" / "source.off"  # the target, where save would write the array source
    theirs.write_text(open(torus).read())
    with pytest.raises(ValueError, match="would overwrite the input"):
        topomap.map(v, f, str(theirs), None).save(str(tmp_path / "in"))
    assert theirs.read_text() == open(torus).read()
    with pytest.raises(ValueError, match="morph times"):
        m.save(str(tmp_path / "x"), morph=[2.0])


def test_ctrl_c_interrupts_a_map_between_stages(tmp_path):
    # a real SIGINT, in a child interpreter: KeyboardInterrupt within a second, and the
    # interpreter goes on working
    script = tmp_path / "interrupt.py"
    script.write_text(f"""
import os, signal, threading, time
import topomap
mesh = {os.path.join(DATA, "bumpy_double_torus.off")!r}
start = time.monotonic()
threading.Timer(0.4, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    topomap.map(mesh, None, mesh, None)
    print("finished", time.monotonic() - start)
except KeyboardInterrupt:
    print("interrupted", time.monotonic() - start)
print("genus", topomap.info(mesh)["genus"])
""")
    out = subprocess.run([os.environ.get("TOPOMAP_PYTHON", "/usr/bin/python3"), str(script)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    words = out.stdout.split()
    assert words[0] == "interrupted", out.stdout
    assert float(words[1]) < 1.5, out.stdout  # the full map takes about 3 s
    assert words[2:] == ["genus", "2"]


@pytest.mark.parametrize("source, target, options", [
    ("torus.off", "bumpy_torus.off", {"rotate": 2}),
    ("double_torus.off", "bumpy_double_torus.off", {"relax": False}),
    ("external/sphere966.off", "external/sphere966.off",
     {"features": {"features": [{"name": "pole", "source": {"vertices": [0]}, "target": {"vertices": [10]}}]}}),
])
def test_round_trip_against_the_command(tmp_path, source, target, options):
    where = lambda name: os.path.join(EXTERNAL, name[len("external/"):]) if name.startswith("external/") else os.path.join(DATA, name)
    a, b = where(source), where(target)
    args = [BINARY, "map", a, b, "-o", str(tmp_path)]
    if "rotate" in options:
        args += ["--rotate", str(options["rotate"])]
    if options.get("relax") is False:
        args += ["--no-relax"]
    if "features" in options:
        (tmp_path / "f.json").write_text(json.dumps(options["features"]))
        args += ["--features", str(tmp_path / "f.json")]
    subprocess.run(args, check=True, capture_output=True)
    report = json.load(open(tmp_path / "report.json"))
    m = topomap.map(a, None, b, None, **options)
    assert m.faces.shape[0] == report["metamesh"]["faces"] and m.source_positions.shape[0] == report["metamesh"]["vertices"]
    assert m.f_star == report["homology_matrix_measured"]
    assert m.certificate == report["certificate"] and m.certificate["valid"]
    assert m.distortion == report["distortion"]
