// The Python module `topomap`: the library on numpy arrays (pybind11).
//
// Meshes come as (V, F) arrays (V: n x 3 numbers, F: m x 3 integers; any memory order, copied
// once) or as a file path, and go through the same validation as the command's files: a bad
// mesh raises ValueError with the command's one-line reason. Results are numpy arrays and plain
// Python objects; nothing is written unless asked. Long computations release the GIL.
#include "cli/commands.h"
#include "cli/distortion_json.h"
#include "cli/info_report.h"
#include "features/feature_map.h"
#include "map/surface_map.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/triangle_indices.h"
#include "param/slice_basis.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace py = pybind11;
using namespace topomap;

namespace {

// nlohmann::json -> Python objects, through Python's own json module (exact for what the
// command writes: numbers, strings, booleans, null, lists, objects).
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

struct Input {
  std::string name;  // for messages: the path, or "source" / "target" / "mesh" for arrays
  mesh::LoadedMesh loaded;
};

bool is_path(const py::handle& h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }

// A mesh given as (V, F) arrays or a file path, read and validated (invalid meshes come back
// with their errors). Raises ValueError for arrays of the wrong shape or kind.
mesh::LoadedMesh load_any(const py::object& v, const py::object& f, const std::string& role, std::string& name) {
  if (is_path(v)) {
    if (!f.is_none()) throw py::value_error(role + ": give a file path or (V, F) arrays, not both");
    name = py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>();
    return mesh::load_mesh(name);
  }
  name = role;
  if (f.is_none()) throw py::value_error(role + ": F (the faces) is missing");
  const py::array va = py::array::ensure(v), fa = py::array::ensure(f);
  if (!va || va.ndim() != 2 || va.shape(1) != 3) throw py::value_error(role + ": V must be an array of shape (n, 3)");
  if (!fa || fa.ndim() != 2 || fa.shape(1) != 3) throw py::value_error(role + ": F must be an integer array of shape (m, 3)");
  const char vk = va.dtype().kind(), fk = fa.dtype().kind();
  if (vk != 'f' && vk != 'i' && vk != 'u') throw py::value_error(role + ": V must hold numbers (dtype " + std::string(py::str(va.dtype())) + ")");
  if (fk != 'i' && fk != 'u') throw py::value_error(role + ": F must hold integers (dtype " + std::string(py::str(fa.dtype())) + ")");
  const auto vd = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(va);
  const auto fd = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(fa);
  mesh::PolygonSoup soup;
  const auto vr = vd.unchecked<2>();
  const auto fr = fd.unchecked<2>();
  for (py::ssize_t i = 0; i < vr.shape(0); ++i) soup.points.push_back({vr(i, 0), vr(i, 1), vr(i, 2)});
  for (py::ssize_t i = 0; i < fr.shape(0); ++i) {
    std::vector<std::size_t> face;
    for (py::ssize_t k = 0; k < 3; ++k) {
      if (fr(i, k) < 0) throw py::value_error(role + ": face " + std::to_string(i) + " uses vertex " + std::to_string(fr(i, k)) + ", which is negative");
      face.push_back(static_cast<std::size_t>(fr(i, k)));
    }
    soup.polygons.push_back(std::move(face));
  }
  return mesh::load_soup(std::move(soup));
}

// The same, refused (ValueError with the command's one-line reason) unless valid.
Input read_input(const py::object& v, const py::object& f, const std::string& role) {
  Input in;
  in.loaded = load_any(v, f, role, in.name);
  if (!in.loaded.ok()) throw py::value_error(in.name + ": " + in.loaded.errors.front().describe());
  return in;
}

py::array_t<double> points_array(const std::vector<mesh::Point3>& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.size()), static_cast<py::ssize_t>(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = p[i][k];
  return a;
}

std::vector<mesh::Point3> mesh_points(const mesh::Mesh& m) {
  std::vector<mesh::Point3> p;
  p.reserve(m.number_of_vertices());
  for (mesh::Vertex v : m.vertices()) p.push_back(m.point(v));
  return p;
}

py::array_t<std::int64_t> triangles_array(const mesh::Mesh& m) {
  const auto t = mesh::triangle_indices(m);
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = t[i][static_cast<std::size_t>(k)];
  return a;
}

// A closed mesh of genus >= 1 (the basis and param commands' input), or ValueError as they refuse.
Input closed_input(const py::object& v, const py::object& f, long& genus) {
  Input in = read_input(v, f, "mesh");
  const mesh::TopologyReport r = mesh::compute_topology_report(in.loaded.mesh);
  if (!r.boundary_loops.empty()) throw py::value_error(in.name + ": surfaces with boundary are mapped through their features (topomap.map)");
  if (r.genus == 0) throw py::value_error(in.name + ": genus-0 meshes are mapped by topomap.map (this needs genus >= 1)");
  genus = r.genus;
  return in;
}

topology::BasisSet bases_of(const Input& in, std::size_t count) {
  try {
    py::gil_scoped_release unlocked;
    return map::default_bases(in.loaded.mesh, count);
  } catch (const std::runtime_error& e) {
    throw py::value_error(in.name + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(in.name + ": " + e.what());
  }
}

// A computed map and what the Python side reads off it.
struct Map {
  Input source, target;
  map::SurfaceMap m;
  std::optional<features::FeatureAlignment> features;

  py::array_t<double> source_positions() const { return points_array(mesh_points(m.meta.mesh)); }
  py::array_t<double> target_positions() const { return points_array(m.meta.target_position); }
  py::array_t<std::int64_t> faces() const { return triangles_array(m.meta.mesh); }
  // Per input vertex (as numbered in the array or file), its meta-vertex.
  py::array_t<std::int64_t> vertex_at(bool target) const {
    const Input& in = target ? this->target : source;
    const std::vector<mesh::Vertex>& at = target ? m.meta.target_vertex_at : m.meta.source_vertex_at;
    const std::size_t n = in.loaded.soup_vertices;
    py::array_t<std::int64_t> a(static_cast<py::ssize_t>(n));
    auto w = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) w(static_cast<py::ssize_t>(i)) = -1;  // an isolated vertex, dropped
    for (std::size_t v = 0; v < in.loaded.mesh.number_of_vertices(); ++v) w(static_cast<py::ssize_t>(in.loaded.input_vertex[v])) = at[v].idx();
    return a;
  }
  py::array_t<double> morph(double t) const {
    if (!(t >= 0 && t <= 1)) throw py::value_error("morph: t must be in [0, 1]");
    std::vector<mesh::Point3> p;
    for (mesh::Vertex v : m.meta.mesh.vertices()) {
      const mesh::Point3 &a = m.meta.mesh.point(v), &b = m.meta.target_position[v.idx()];
      p.emplace_back((1 - t) * a.x() + t * b.x(), (1 - t) * a.y() + t * b.y(), (1 - t) * a.z() + t * b.z());
    }
    return points_array(p);
  }
  // Values per source vertex (n or n x k) carried to the target's vertices: each target vertex
  // is a meta-vertex inside a source triangle; the values are interpolated there.
  py::array_t<double> transfer(const py::array_t<double, py::array::c_style | py::array::forcecast>& values) const {
    const std::size_t n = source.loaded.soup_vertices;
    if ((values.ndim() != 1 && values.ndim() != 2) || static_cast<std::size_t>(values.shape(0)) != n)
      throw py::value_error("transfer: expected one value (or row) per source vertex: " + std::to_string(n) + " rows");
    const py::ssize_t k = values.ndim() == 2 ? values.shape(1) : 1;
    const double* data = values.data();
    const mesh::Mesh& tm = target.loaded.mesh;
    const std::size_t width = static_cast<std::size_t>(k);
    std::vector<double> out(tm.number_of_vertices() * width, 0.0);
    for (mesh::Vertex x : tm.vertices())
      for (const auto& [input, w] : map::source_input_location(m, m.meta.target_vertex_at[x.idx()])) {
        const std::size_t row = source.loaded.input_vertex[input.idx()];
        for (std::size_t j = 0; j < width; ++j) out[x.idx() * width + j] += w * data[row * width + j];
      }
    // rows in the target's numbering (isolated vertices get NaN)
    const std::size_t rows = target.loaded.soup_vertices;
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
    if (values.ndim() == 2) shape.push_back(k);
    py::array_t<double> a(shape);
    double* o = a.mutable_data();
    std::fill(o, o + rows * static_cast<std::size_t>(k), std::nan(""));
    for (std::size_t v = 0; v < tm.number_of_vertices(); ++v)
      for (py::ssize_t j = 0; j < k; ++j)
        o[target.loaded.input_vertex[v] * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)] = out[v * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)];
    return a;
  }
  py::dict certificate() const {
    const map::MapCertificate& c = m.certificate;
    py::dict d;
    d["source_embedding_injective"] = c.source_embedding_injective;
    d["target_embedding_injective"] = c.target_embedding_injective;
    d["overlay_valid"] = c.overlay_valid;
    d["metamesh_manifold"] = c.metamesh_manifold;
    d["contains_every_vertex"] = c.contains_every_vertex;
    d["homology_matches_prediction"] = c.homology_matches_prediction;
    if (c.features_requested) d["features_aligned"] = c.features_aligned;
    d["valid"] = c.valid();
    d["problem"] = c.problem;
    return d;
  }
  py::dict timings() const {
    const map::MapTimings& t = m.timings;
    py::dict d;
    d["features"] = t.features;
    d["bases"] = t.bases;
    d["embeddings"] = t.embeddings;
    d["relax"] = t.relax;
    d["overlay"] = t.overlay;
    d["metamesh"] = t.metamesh;
    d["homology"] = t.homology;
    return d;
  }
};

std::optional<map::Matrix> homology_matrix(const py::object& h, long genus) {
  if (h.is_none()) return std::nullopt;
  map::Matrix f;
  try {
    f = h.cast<map::Matrix>();
  } catch (const py::cast_error&) {
    throw py::value_error("homology: expected a 2g x 2g matrix of integers (a list of lists)");
  }
  const std::size_t n = static_cast<std::size_t>(2 * genus);
  if (f.size() != n) throw py::value_error("homology: expected " + std::to_string(n) + " rows for genus " + std::to_string(genus));
  for (const auto& row : f)
    if (row.size() != n) throw py::value_error("homology: every row needs " + std::to_string(n) + " entries");
  if (!map::is_symplectic(f)) throw py::value_error("homology: the matrix is not symplectic (it preserves no intersection form)");
  return f;
}

Map compute_map(const py::object& va, const py::object& fa, const py::object& vb, const py::object& fb, int rotate, const py::object& homology,
                const py::object& features, bool relax, bool homotopy_auto) {
  Map out{read_input(va, fa, "source"), read_input(vb, fb, "target"), {}, std::nullopt};
  const mesh::TopologyReport rs = mesh::compute_topology_report(out.source.loaded.mesh), rt = mesh::compute_topology_report(out.target.loaded.mesh);
  if (rs.genus != rt.genus)
    throw py::value_error(out.target.name + ": genus " + std::to_string(rt.genus) + " differs from the source's genus " + std::to_string(rs.genus));
  const std::optional<map::Matrix> wanted = homology_matrix(homology, rs.genus);
  const bool open = !rs.boundary_loops.empty() || !rt.boundary_loops.empty();
  std::vector<features::FeatureSpec> specs;
  if (!features.is_none()) {
    const std::string text = py::str(py::module_::import("json").attr("dumps")(features)).cast<std::string>();
    try {
      specs = features::parse_features(text, "features");
    } catch (const features::FeatureError& e) {
      throw py::value_error(e.what());
    }
  }
  if ((!features.is_none() || open) && (rotate != 0 || wanted || homotopy_auto))
    throw py::value_error("features (and surfaces with boundary) map with rotation 0 and basis 0: rotate, homology and homotopy='auto' do not combine with them yet");
  map::MapOptions options;
  options.rotate = rotate;
  options.relax = relax ? map::MapOptions::Relax::Always : map::MapOptions::Relax::Never;
  options.homotopy_auto = homotopy_auto;
  try {
    py::gil_scoped_release unlocked;  // nothing below touches Python
    if (!features.is_none() || open) {
      std::vector<features::FeatureCurve> curves[2];
      std::vector<mesh::Vertex> markers[2];
      const Input* in[2] = {&out.source, &out.target};
      for (int i = 0; i < 2; ++i) {
        curves[i] = features::resolve_curves(in[i]->loaded.mesh, specs, i == 0, in[i]->loaded.input_vertex);
        markers[i] = features::resolve_boundaries(in[i]->loaded.mesh, specs, i == 0, in[i]->loaded.input_vertex);
      }
      features::FeatureMapOptions fo;
      fo.relax = relax;
      features::FeatureMap fm = features::map_with_features(out.source.loaded.mesh, out.target.loaded.mesh, curves[0], curves[1], markers[0], markers[1], fo);
      out.m = std::move(fm.map);
      out.features = std::move(fm.features);
    } else if (wanted) {
      out.m = map::map_in_class(out.source.loaded.mesh, out.target.loaded.mesh, options, *wanted);
    } else {
      out.m = map::map_surfaces(out.source.loaded.mesh, out.target.loaded.mesh, options);
    }
  } catch (const features::FeatureError& e) {
    throw py::value_error(e.what());
  } catch (const std::runtime_error& e) {
    throw py::value_error(out.source.name + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(out.source.name + ": " + e.what());
  }
  if (!out.m.certificate.valid()) throw py::value_error(out.source.name + ": the map failed its certificate: " + out.m.certificate.problem);
  return out;
}

}  // namespace

PYBIND11_MODULE(topomap, module) {
  module.doc() = "topomap: certified, bijective maps between triangle meshes of the same topology, on numpy arrays";

  module.def(
      "info",
      [](const py::object& v, const py::object& f) {
        cli::MeshInfo info;
        info.loaded = load_any(v, f, "mesh", info.file);
        if (info.loaded.ok()) info.topology = mesh::compute_topology_report(info.loaded.mesh);
        return to_python(cli::to_json(info));
      },
      py::arg("V"), py::arg("F") = py::none(),
      "Vertices, edges, faces, components, boundary loops, Euler characteristic, genus, validity and errors of a mesh "
      "((V, F) arrays or a file path): the keys of `topomap info --json`.");

  module.def(
      "basis",
      [](const py::object& v, const py::object& f, std::size_t count) {
        if (count == 0) throw py::value_error("count: expected a positive integer");
        long genus = 0;
        const Input in = closed_input(v, f, genus);
        const topology::BasisSet set = bases_of(in, count);
        py::dict d = to_python(cli::basis_json(genus, in.loaded.mesh.number_of_vertices(), set));
        d["V"] = points_array(mesh_points(set.mesh));
        d["F"] = triangles_array(set.mesh);
        return d;
      },
      py::arg("V"), py::arg("F") = py::none(), py::kw_only(), py::arg("count") = 1,
      "`count` canonical homology bases of a closed mesh of genus >= 1 through one base vertex, as `topomap basis` "
      "writes them in basis.json (loops as vertex indices of the mesh they live on, from the base to the base; intersection "
      "matrix; classes), with that mesh as V and F (the input subdivided where loops needed room; its first vertices are the input's).");

  module.def(
      "param",
      [](const py::object& v, const py::object& f, std::size_t basis) {
        long genus = 0;
        const Input in = closed_input(v, f, genus);
        const topology::BasisSet set = bases_of(in, basis + 1);
        if (basis >= set.bases.size())
          throw py::value_error(in.name + ": basis " + std::to_string(basis) + " not found (" + std::to_string(set.bases.size()) + " bases)");
        param::DiskEmbedding e;
        try {
          py::gil_scoped_release unlocked;
          e = param::embed_disk(param::slice_along_basis(set, basis));
        } catch (const std::exception& x) {
          throw py::value_error(in.name + ": " + x.what());
        }
        if (!e.certificate.valid()) throw py::value_error(in.name + ": the embedding failed its certificate: " + e.certificate.describe());
        const mesh::Mesh& disk = e.sliced.disk.mesh;
        py::array_t<double> uv({static_cast<py::ssize_t>(e.uv.size()), static_cast<py::ssize_t>(2)});
        auto w = uv.mutable_unchecked<2>();
        for (std::size_t i = 0; i < e.uv.size(); ++i) {
          w(static_cast<py::ssize_t>(i), 0) = e.uv[i].x;
          w(static_cast<py::ssize_t>(i), 1) = e.uv[i].y;
        }
        py::array_t<std::int64_t> to_surface(static_cast<py::ssize_t>(disk.number_of_vertices()));
        auto t = to_surface.mutable_unchecked<1>();
        for (mesh::Vertex d : disk.vertices()) t(d.idx()) = e.sliced.disk.original_vertex[d.idx()].idx();
        std::vector<std::array<double, 2>> corners;
        for (const exact::Point2& c : e.domain.corners) corners.push_back({c.x, c.y});
        py::dict d;
        d["UV"] = std::move(uv);
        d["F"] = triangles_array(disk);
        d["to_surface"] = std::move(to_surface);
        d["surface_V"] = points_array(mesh_points(e.sliced.surface));
        d["surface_F"] = triangles_array(e.sliced.surface);
        d["corners"] = corners;
        d["letters"] = e.domain.letters;
        d["certificate"] = py::dict(py::arg("valid") = e.certificate.valid(), py::arg("problem") = e.certificate.valid() ? std::string() : e.certificate.describe());
        return d;
      },
      py::arg("V"), py::arg("F") = py::none(), py::kw_only(), py::arg("basis") = 0,
      "The canonical fundamental domain of a closed mesh of genus >= 1 (as `topomap param`): the mesh cut along canonical "
      "basis `basis` (UV: the disk on the unit square or regular 4g-gon, F: its triangles, to_surface: per disk vertex its "
      "vertex of surface_V/surface_F, the closed mesh it was cut from), the polygon's corners and side letters, and the "
      "certificate (the embedding is refused unless certified injective).");

  py::class_<Map>(module, "Map", "A certified map from the source surface onto the target (its meta-mesh carries both geometries).")
      .def_property_readonly("source_positions", &Map::source_positions, "meta-vertices on the source surface (N x 3)")
      .def_property_readonly("target_positions", &Map::target_positions, "the same meta-vertices on the target surface (N x 3)")
      .def_property_readonly("faces", &Map::faces, "meta-mesh triangles (M x 3)")
      .def_property_readonly("source_vertex", [](const Map& m) { return m.vertex_at(false); }, "per source vertex, its meta-vertex (-1: dropped as isolated)")
      .def_property_readonly("target_vertex", [](const Map& m) { return m.vertex_at(true); }, "per target vertex, its meta-vertex (-1: dropped as isolated)")
      .def_property_readonly("genus", [](const Map& m) { return m.m.genus; })
      .def_property_readonly("f_star", [](const Map& m) { return m.m.computed; }, "the induced map on H1, measured on the meta-mesh (rows: images of a1, b1, ...)")
      .def_property_readonly("f_star_predicted", [](const Map& m) { return m.m.predicted; })
      .def_property_readonly("certificate", &Map::certificate)
      .def_property_readonly("distortion", [](const Map& m) { return to_python(cli::distortion_json(m.m.distortion)); },
                             "symmetric Dirichlet, conformal and area distortion (mean, p95, max) as in report.json")
      .def_property_readonly("relaxed", [](const Map& m) { return m.m.relaxation.relaxed; })
      .def_property_readonly("timings", &Map::timings, "seconds per stage")
      .def("morph", &Map::morph, py::arg("t"), "meta-vertex positions at (1 - t) source + t target")
      .def("transfer", &Map::transfer, py::arg("values"),
           "values per source vertex (n or n x k) carried to the target's vertices through the map (interpolated)");

  module.def(
      "map",
      [](const py::object& va, const py::object& fa, const py::object& vb, const py::object& fb, int rotate, const py::object& homology,
         const py::object& features, bool relax, const std::string& homotopy) {
        if (homotopy != "bases" && homotopy != "auto") throw py::value_error("homotopy: expected 'bases' or 'auto', got '" + homotopy + "'");
        if (rotate < 0) throw py::value_error("rotate: expected a non-negative integer");
        return compute_map(va, fa, vb, fb, rotate, homology, features, relax, homotopy == "auto");
      },
      py::arg("VA"), py::arg("FA"), py::arg("VB"), py::arg("FB"), py::kw_only(), py::arg("rotate") = 0, py::arg("homology") = py::none(),
      py::arg("features") = py::none(), py::arg("relax") = true, py::arg("homotopy") = "bases",
      "Map the source (VA, FA) onto the target (VB, FB) (arrays, or file paths with FA/FB None), as `topomap map` does: "
      "rotate (K), homology (a 2g x 2g symplectic matrix), features (the feature file's structure as dicts and lists), "
      "relax (False: the paper's construction), homotopy='auto'. Raises ValueError with the command's one-line reason.");
}
