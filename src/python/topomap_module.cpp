// The Python module `topomap`: the library on numpy arrays (pybind11).
//
// Meshes come as (V, F) arrays (V: n x 3 numbers, F: m x 3 integers; any memory order, copied
// once) or as a file path, and go through the same validation as the command's files: a bad
// mesh raises ValueError with the command's one-line reason. Results are numpy arrays and plain
// Python objects; nothing is written unless asked. Long computations release the GIL.
#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/distortion_json.h"
#include "cli/info_report.h"
#include "cli/map_outputs.h"
#include "features/feature_map.h"
#include "map/surface_map.h"
#include "mesh/interrupt.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/triangle_indices.h"
#include "param/slice_basis.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace py = pybind11;
using namespace topomap;

namespace {

// nlohmann::json -> Python objects, through Python's own json module (exact for what the
// command writes: numbers, strings, booleans, null, lists, objects).
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// Runs `work` on a thread of its own that watches an interrupt flag, while the calling (Python)
// thread waits without the GIL and looks for signals every 50 ms: Ctrl-C raises the flag, the
// work stops at its next check (mesh::check_interrupt) and KeyboardInterrupt is raised here.
// Exceptions of the work are rethrown here.
template <class Work>
auto interruptible(Work&& work) -> decltype(work()) {
  using Result = decltype(work());
  std::atomic<bool> stop{false};
  std::optional<Result> result;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::thread worker([&] {
    {
      const mesh::InterruptWatch watch(&stop);
      try {
        result.emplace(work());
      } catch (...) {
        error = std::current_exception();
      }
    }
    const std::lock_guard<std::mutex> lock(mutex);
    done = true;
    finished.notify_one();
  });
  for (;;) {
    {
      const py::gil_scoped_release unlocked;
      std::unique_lock<std::mutex> lock(mutex);
      if (finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
    }
    if (PyErr_CheckSignals() != 0) {  // the signal's handler raised (KeyboardInterrupt)
      stop = true;
      {
        const py::gil_scoped_release unlocked;
        worker.join();
      }
      throw py::error_already_set();
    }
  }
  {
    const py::gil_scoped_release unlocked;
    worker.join();
  }
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

struct Input {
  std::string name;  // for messages: the path, or "source" / "target" / "mesh" for arrays
  mesh::LoadedMesh loaded;
  bool from_file = false;
  mesh::PolygonSoup soup;  // arrays: what was given, for Map.save to write as the input file
};

bool is_path(const py::handle& h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }

// A mesh given as (V, F) arrays or a file path, read and validated (invalid meshes come back
// with their errors). Raises ValueError for arrays of the wrong shape or kind.
mesh::LoadedMesh load_any(const py::object& v, const py::object& f, const std::string& role, std::string& name,
                          mesh::PolygonSoup* kept = nullptr) {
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
  if (kept) *kept = soup;
  return mesh::load_soup(std::move(soup));
}

// The same, refused (ValueError with the command's one-line reason) unless valid.
Input read_input(const py::object& v, const py::object& f, const std::string& role) {
  Input in;
  in.from_file = is_path(v);
  in.loaded = load_any(v, f, role, in.name, &in.soup);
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
    return interruptible([&] { return map::default_bases(in.loaded.mesh, count); });
  } catch (const std::runtime_error& e) {
    throw py::value_error(in.name + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(in.name + ": " + e.what());
  }
}

// Closest-point location on a triangle mesh (CGAL's AABB tree): the face and barycentric weights.
class Locator {
 public:
  explicit Locator(const mesh::Mesh& m) : mesh_(m) { CGAL::Polygon_mesh_processing::build_AABB_tree(m, tree_); }
  std::pair<mesh::Face, std::array<double, 3>> locate(const mesh::Point3& p) const {
    const auto at = CGAL::Polygon_mesh_processing::locate_with_AABB_tree(p, tree_, mesh_);
    return {at.first, {at.second[0], at.second[1], at.second[2]}};
  }

 private:
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, CGAL::AABB_face_graph_triangle_primitive<mesh::Mesh>>>;
  const mesh::Mesh& mesh_;
  Tree tree_;
};

// A meta-face's corners in the order of its row of Map.faces (mesh::triangle_indices).
std::array<mesh::Vertex, 3> row_corners(const mesh::Mesh& m, mesh::Face f) {
  const auto h = m.halfedge(f);
  return {m.target(h), m.target(m.next(h)), m.source(h)};
}
// CGAL's locate gives weights of source(halfedge(f)), target(...), target(next(...)): reordered
// to row_corners' order.
std::array<double, 3> row_weights(const std::array<double, 3>& w) { return {w[1], w[2], w[0]}; }

// An input face's corners in the order of its row of F (as the array or file lists them).
std::array<mesh::Vertex, 3> input_corners(const mesh::LoadedMesh& in, std::size_t f) {
  const auto& c = in.face_corners[f];
  return {mesh::Vertex(c[0]), mesh::Vertex(c[1]), mesh::Vertex(c[2])};
}

// Weights of p in the triangle (a, b, c), p projected onto its plane.
std::array<double, 3> weights_in(const mesh::Point3& a, const mesh::Point3& b, const mesh::Point3& c, const mesh::Point3& p) {
  const auto w = CGAL::Polygon_mesh_processing::barycentric_coordinates(a, b, c, p, mesh::Kernel());
  return {w[0], w[1], w[2]};
}

// One side's view of the meta-mesh: per meta-face the input face it lies in and its corners'
// weights there (M, M x 3 x 3), as numpy arrays, computed once.
struct FaceLocation {
  py::array_t<std::int64_t> face;
  py::array_t<double> weights;
};

// A computed map and what the Python side reads off it.
struct Map {
  Input source, target;
  map::SurfaceMap m;
  std::optional<features::FeatureMap> fm;  // a feature map (its `map` moved into m)
  map::MapOptions options;
  std::optional<map::Matrix> wanted;
  std::vector<std::string> landmark_names;  // per landmark (options.relaxation.landmarks), its name if given
  long genus = 0;
  std::size_t boundaries = 0;
  double seconds = 0;
  std::optional<py::array_t<std::int64_t>> faces_array;
  std::optional<FaceLocation> on_source, on_target;
  std::unique_ptr<Locator> meta_locator;  // on the meta-mesh's source geometry

  // The meta-vertices' positions, viewed in place (read-only, kept alive by the Map).
  static py::array_t<double> view(const mesh::Point3* p, std::size_t n, py::handle owner) {
    static_assert(sizeof(mesh::Point3) == 3 * sizeof(double));
    py::array_t<double> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(3)},
                          {static_cast<py::ssize_t>(sizeof(mesh::Point3)), static_cast<py::ssize_t>(sizeof(double))},
                          reinterpret_cast<const double*>(p), owner);
    read_only(a);
    return a;
  }
  // Arrays the Map hands out more than once (and reads itself) cannot be changed from Python.
  static void read_only(const py::array& a) { a.attr("setflags")(py::arg("write") = false); }
  py::array_t<double> source_positions(py::handle self) const {
    const mesh::Mesh& mm = m.meta.mesh;
    if (mm.has_garbage()) return points_array(mesh_points(mm));
    return view(mm.points().data(), mm.number_of_vertices(), self);
  }
  py::array_t<double> target_positions(py::handle self) const { return view(m.meta.target_position.data(), m.meta.target_position.size(), self); }
  py::array_t<std::int64_t> faces() {
    if (!faces_array) {
      faces_array = triangles_array(m.meta.mesh);
      read_only(*faces_array);
    }
    return *faces_array;
  }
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

  // Per meta-face, the input face of one side it lies in and its corners' weights there: the
  // face is located at the meta-face's centroid (CGAL's AABB tree on the input), the corners'
  // weights computed in that face's plane.
  const FaceLocation& located(bool target_side) {
    std::optional<FaceLocation>& cache = target_side ? on_target : on_source;
    if (cache) return *cache;
    const mesh::Mesh& mm = m.meta.mesh;
    const mesh::LoadedMesh& side = (target_side ? target : source).loaded;
    const mesh::Mesh& input = side.mesh;
    auto position = [&](mesh::Vertex v) -> const mesh::Point3& { return target_side ? m.meta.target_position[v.idx()] : mm.point(v); };
    const std::size_t n = mm.number_of_faces();
    std::vector<std::int64_t> face(n);
    std::vector<double> weights(9 * n);
    {
      const py::gil_scoped_release unlocked;
      const Locator locator(input);
      for (mesh::Face f : mm.faces()) {
        const std::array<mesh::Vertex, 3> c = row_corners(mm, f);
        const mesh::Point3 &p0 = position(c[0]), &p1 = position(c[1]), &p2 = position(c[2]);
        const mesh::Point3 centroid((p0.x() + p1.x() + p2.x()) / 3, (p0.y() + p1.y() + p2.y()) / 3, (p0.z() + p1.z() + p2.z()) / 3);
        const mesh::Face in = locator.locate(centroid).first;
        face[f.idx()] = in.idx();
        const std::array<mesh::Vertex, 3> t = input_corners(side, in.idx());
        for (int k = 0; k < 3; ++k) {
          const std::array<double, 3> w = weights_in(input.point(t[0]), input.point(t[1]), input.point(t[2]), position(c[k]));
          for (int j = 0; j < 3; ++j) weights[9 * f.idx() + 3 * k + j] = w[j];
        }
      }
    }
    FaceLocation out;
    out.face = py::array_t<std::int64_t>(static_cast<py::ssize_t>(n), face.data());
    out.weights = py::array_t<double>({static_cast<py::ssize_t>(n), py::ssize_t{3}, py::ssize_t{3}}, weights.data());
    read_only(out.face);
    read_only(out.weights);
    cache = std::move(out);
    return *cache;
  }
  py::tuple face_location(bool target_side) {
    const FaceLocation& l = located(target_side);
    return py::make_tuple(l.face, l.weights);
  }

  // Points on the source, given as positions (n x 3, each taken to its closest point of the
  // source) or as (faces, weights) of the source's triangles: their images on the target as
  // (faces, weights) of the target's triangles. The meta-face a point falls in carries it
  // affinely (the map is linear on each meta-face).
  py::tuple locate_on_target(const py::object& points, const py::object& weights) {
    const mesh::Mesh& sm = source.loaded.mesh;
    std::vector<mesh::Point3> p;
    if (weights.is_none()) {
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
      if (!a || a.ndim() != 2 || a.shape(1) != 3) throw py::value_error("locate_on_target: expected points as an (n, 3) array, or faces and weights");
      const auto r = a.unchecked<2>();
      for (py::ssize_t i = 0; i < r.shape(0); ++i) p.emplace_back(r(i, 0), r(i, 1), r(i, 2));
    } else {
      const auto fa = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(points);
      const auto wa = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(weights);
      if (!fa || !wa || fa.ndim() != 1 || wa.ndim() != 2 || wa.shape(1) != 3 || wa.shape(0) != fa.shape(0))
        throw py::value_error("locate_on_target: expected faces (n,) and weights (n, 3) of the source's triangles");
      const auto fr = fa.unchecked<1>();
      const auto wr = wa.unchecked<2>();
      for (py::ssize_t i = 0; i < fr.shape(0); ++i) {
        if (fr(i) < 0 || static_cast<std::size_t>(fr(i)) >= sm.number_of_faces())
          throw py::value_error("locate_on_target: face " + std::to_string(fr(i)) + " is not a face of the source (" + std::to_string(sm.number_of_faces()) + " faces)");
        const std::array<mesh::Vertex, 3> c = input_corners(source.loaded, static_cast<std::size_t>(fr(i)));
        double x[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < 3; ++j) x[j] += wr(i, k) * sm.point(c[k])[j];
        p.emplace_back(x[0], x[1], x[2]);
      }
    }
    const FaceLocation& t = located(true);
    const auto tf = t.face.unchecked<1>();
    const auto tw = t.weights.unchecked<3>();
    py::array_t<std::int64_t> faces(static_cast<py::ssize_t>(p.size()));
    py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{3}});
    auto fo = faces.mutable_unchecked<1>();
    auto wo = out.mutable_unchecked<2>();
    {
      const py::gil_scoped_release unlocked;
      if (!meta_locator) meta_locator = std::make_unique<Locator>(m.meta.mesh);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto [mf, cgal_weights] = meta_locator->locate(p[i]);
        const std::array<double, 3> w = row_weights(cgal_weights);
        const auto k = static_cast<py::ssize_t>(i);
        fo(k) = tf(mf.idx());
        for (int j = 0; j < 3; ++j) wo(k, j) = w[0] * tw(mf.idx(), 0, j) + w[1] * tw(mf.idx(), 1, j) + w[2] * tw(mf.idx(), 2, j);
      }
    }
    return py::make_tuple(faces, out);
  }

  // Values per vertex of one side (n or n x k) carried to the other side's vertices: each vertex
  // there is a meta-vertex inside a triangle of this side; the values are interpolated there.
  py::array_t<double> transfer(const py::array_t<double, py::array::c_style | py::array::forcecast>& values, bool backwards) {
    const Input& from = backwards ? target : source;
    const Input& to = backwards ? source : target;
    const std::size_t n = from.loaded.soup_vertices;
    if ((values.ndim() != 1 && values.ndim() != 2) || static_cast<std::size_t>(values.shape(0)) != n)
      throw py::value_error(std::string(backwards ? "transfer_back" : "transfer") + ": expected one value (or row) per " +
                            (backwards ? "target" : "source") + " vertex: " + std::to_string(n) + " rows");
    const std::size_t width = values.ndim() == 2 ? static_cast<std::size_t>(values.shape(1)) : 1;
    const double* data = values.data();
    const mesh::Mesh& tm = to.loaded.mesh;
    std::vector<double> out(tm.number_of_vertices() * width, 0.0);
    if (!backwards) {
      for (mesh::Vertex x : tm.vertices())
        for (const auto& [input, w] : map::source_input_location(m, m.meta.target_vertex_at[x.idx()])) {
          const std::size_t row = source.loaded.input_vertex[input.idx()];
          for (std::size_t j = 0; j < width; ++j) out[x.idx() * width + j] += w * data[row * width + j];
        }
    } else {
      // each source vertex in a meta-face around it, that meta-face in a target triangle
      const FaceLocation& t = located(true);
      const auto tf = t.face.unchecked<1>();
      const auto tw = t.weights.unchecked<3>();
      const mesh::Mesh& mm = m.meta.mesh;
      for (mesh::Vertex x : tm.vertices()) {
        const mesh::Vertex v = m.meta.source_vertex_at[x.idx()];
        const auto h = mm.halfedge(v);  // points to v
        const mesh::Face f = mm.face(h) != mesh::Mesh::null_face() ? mm.face(h) : mm.face(mm.opposite(h));
        const std::array<mesh::Vertex, 3> c = row_corners(mm, f);
        const int k = c[0] == v ? 0 : c[1] == v ? 1 : 2;
        const std::array<mesh::Vertex, 3> b = input_corners(target.loaded, static_cast<std::size_t>(tf(f.idx())));
        for (int i = 0; i < 3; ++i) {
          const std::size_t row = target.loaded.input_vertex[b[static_cast<std::size_t>(i)].idx()];
          const double w = tw(f.idx(), k, i);
          for (std::size_t j = 0; j < width; ++j) out[x.idx() * width + j] += w * data[row * width + j];
        }
      }
    }
    // rows in the receiving side's numbering (isolated vertices get NaN)
    const std::size_t rows = to.loaded.soup_vertices;
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
    if (values.ndim() == 2) shape.push_back(static_cast<py::ssize_t>(width));
    py::array_t<double> a(shape);
    double* o = a.mutable_data();
    std::fill(o, o + rows * width, std::nan(""));
    for (std::size_t v = 0; v < tm.number_of_vertices(); ++v)
      for (std::size_t j = 0; j < width; ++j) o[to.loaded.input_vertex[v] * width + j] = out[v * width + j];
    return a;
  }

  // The command's files in `dir` (created if needed). Inputs given as arrays are written there
  // first, as source.off and target.off, so that report.json names real files and
  // `topomap verify DIR` can check the map against them.
  void save(const std::string& dir_name, const std::vector<double>& morphs) {
    for (double t : morphs)
      if (!(t >= 0 && t <= 1)) throw py::value_error("save: morph times must be in [0, 1]");
    const std::filesystem::path dir = dir_name;
    if (!cli::make_output_dir(dir)) throw py::value_error(dir_name + ": cannot create the output directory");
    const Input* in[2] = {&source, &target};
    std::string files[2];
    for (int i = 0; i < 2; ++i) files[i] = in[i]->from_file ? in[i]->name : (dir / (i == 0 ? "source.off" : "target.off")).string();
    std::vector<std::string> written = cli::map_output_names(morphs);
    for (int i = 0; i < 2; ++i)
      if (!in[i]->from_file) written.push_back(std::filesystem::path(files[i]).filename().string());
    for (int i = 0; i < 2; ++i)
      for (const std::string& name : written)
        if (in[i]->from_file && cli::same_file(dir / name, in[i]->name))
          throw py::value_error(in[i]->name + ": writing " + (dir / name).string() + " would overwrite the input");
    for (int i = 0; i < 2; ++i) {
      if (in[i]->from_file) continue;
      std::ofstream o(files[i]);
      o.precision(std::numeric_limits<double>::max_digits10);
      o << "OFF\n" << in[i]->soup.points.size() << ' ' << in[i]->soup.polygons.size() << " 0\n";
      for (const auto& p : in[i]->soup.points) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      for (const auto& f : in[i]->soup.polygons) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
      if (!o) throw py::value_error(files[i] + ": cannot write the input mesh");
    }
    const cli::MapRun r = run(files[0], files[1]);
    bool ok = false;
    {
      const py::gil_scoped_release unlocked;
      ok = cli::write_map_outputs(dir, r, morphs);
    }
    if (!ok) throw py::value_error(dir_name + ": cannot write the outputs");
  }

  // What write_map_outputs and certificate_json read, inputs named by `files`.
  cli::MapRun run(const std::string& source_file, const std::string& target_file) const {
    cli::MapRun r;
    r.files[0] = source_file;
    r.files[1] = target_file;
    r.meshes[0] = &source.loaded;
    r.meshes[1] = &target.loaded;
    r.genus = genus;
    r.boundaries = boundaries;
    r.options = &options;
    r.wanted = &wanted;
    r.map = &m;
    r.features = fm ? &*fm : nullptr;
    r.landmark_names = landmark_names;
    r.seconds = seconds;
    return r;
  }
  // report.json's certificate, with the same keys
  py::object certificate() const { return to_python(cli::certificate_json(run(source.name, target.name))); }
  // seconds per stage and the total, as report.json's timings_s
  py::object timings() const { return to_python(cli::timings_json(m.timings, seconds)); }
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

// Landmarks as the file has them ({"landmarks": [...]}, as dicts and lists) or as an (n, 2)
// array-like of (source vertex, target vertex) numbers.
std::vector<features::FeatureSpec> landmark_specs(const py::object& landmarks) {
  if (landmarks.is_none()) return {};
  const std::string where = "landmarks";
  if (py::isinstance<py::dict>(landmarks)) {
    const std::string text = py::str(py::module_::import("json").attr("dumps")(landmarks)).cast<std::string>();
    try {
      return features::parse_landmarks(text, where);
    } catch (const features::FeatureError& e) {
      throw py::value_error(e.what());
    }
  }
  std::vector<std::vector<long long>> pairs;
  try {
    pairs = py::module_::import("numpy").attr("asarray")(landmarks).attr("tolist")().cast<std::vector<std::vector<long long>>>();
  } catch (const std::exception&) {
    throw py::value_error("landmarks: expected {\"landmarks\": [...]} or an (n, 2) array of (source vertex, target vertex) numbers");
  }
  if (pairs.empty()) throw py::value_error("landmarks: the list is empty");
  std::vector<features::FeatureSpec> specs;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i].size() != 2 || pairs[i][0] < 0 || pairs[i][1] < 0)
      throw py::value_error("landmarks: row " + std::to_string(i) + " is not two non-negative vertex numbers");
    features::FeatureSpec f;
    f.source.vertices = {static_cast<std::size_t>(pairs[i][0])};
    f.target.vertices = {static_cast<std::size_t>(pairs[i][1])};
    specs.push_back(std::move(f));
  }
  return specs;
}

Map compute_map(const py::object& va, const py::object& fa, const py::object& vb, const py::object& fb, int rotate, const py::object& homology,
                const py::object& features, bool relax, bool homotopy_auto, const py::object& landmarks) {
  Map out;
  out.source = read_input(va, fa, "source");
  out.target = read_input(vb, fb, "target");
  const mesh::TopologyReport rs = mesh::compute_topology_report(out.source.loaded.mesh), rt = mesh::compute_topology_report(out.target.loaded.mesh);
  if (rs.genus != rt.genus)
    throw py::value_error(out.target.name + ": genus " + std::to_string(rt.genus) + " differs from the source's genus " + std::to_string(rs.genus));
  if (rs.boundary_loops.size() != rt.boundary_loops.size())
    throw py::value_error(out.target.name + ": " + std::to_string(rt.boundary_loops.size()) + " boundary loops differ from the source's " +
                          std::to_string(rs.boundary_loops.size()));
  out.genus = rs.genus;
  out.boundaries = rs.boundary_loops.size();
  out.wanted = homology_matrix(homology, rs.genus);
  const bool open = !rs.boundary_loops.empty();
  std::vector<features::FeatureSpec> specs;
  if (!features.is_none()) {
    const std::string text = py::str(py::module_::import("json").attr("dumps")(features)).cast<std::string>();
    try {
      specs = features::parse_features(text, "features");
    } catch (const features::FeatureError& e) {
      throw py::value_error(e.what());
    }
  }
  if (open && rotate != 0) throw py::value_error("surfaces with boundary are mapped through the feature construction: rotate does not apply");
  if (!features.is_none() && (out.wanted || homotopy_auto))
    throw py::value_error("features map with each surface's basis routed clear of them: homology and homotopy='auto' do not combine with them yet (rotate does)");
  if (!landmarks.is_none() && (!features.is_none() || open))
    throw py::value_error("landmarks are soft correspondences for closed surfaces without features; give them as point features there");
  const std::vector<features::FeatureSpec> marks = landmark_specs(landmarks);
  map::MapOptions& options = out.options;
  try {
    const std::vector<mesh::Vertex> s = features::resolve_landmarks(out.source.loaded.mesh, marks, true, out.source.loaded.input_vertex);
    const std::vector<mesh::Vertex> t = features::resolve_landmarks(out.target.loaded.mesh, marks, false, out.target.loaded.input_vertex);
    for (std::size_t i = 0; i < s.size(); ++i) options.relaxation.landmarks.push_back({s[i], t[i]});
  } catch (const features::FeatureError& e) {
    throw py::value_error(std::string("landmarks: ") + e.what());
  }
  for (const features::FeatureSpec& l : marks) out.landmark_names.push_back(l.name);
  options.rotate = rotate;
  options.relax = relax ? map::MapOptions::Relax::Always : map::MapOptions::Relax::Never;
  options.homotopy_auto = homotopy_auto;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    // nothing in the work touches Python
    interruptible([&] {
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
        fo.rotate = rotate;
        out.fm = features::map_with_features(out.source.loaded.mesh, out.target.loaded.mesh, curves[0], curves[1], markers[0], markers[1], fo);
        out.m = std::move(out.fm->map);
      } else if (out.wanted) {
        out.m = map::map_in_class(out.source.loaded.mesh, out.target.loaded.mesh, options, *out.wanted);
      } else {
        out.m = map::map_surfaces(out.source.loaded.mesh, out.target.loaded.mesh, options);
      }
      return true;
    });
  } catch (const features::FeatureError& e) {
    throw py::value_error(e.what());
  } catch (const std::runtime_error& e) {
    throw py::value_error(out.source.name + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(out.source.name + ": " + e.what());
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
          e = interruptible([&] { return param::embed_disk(param::slice_along_basis(set, basis)); });
        } catch (const py::error_already_set&) {
          throw;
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
      .def_property_readonly("source_positions", [](py::object self) { return self.cast<const Map&>().source_positions(self); },
                             "meta-vertices on the source surface (N x 3; a read-only view of the map's own storage)")
      .def_property_readonly("target_positions", [](py::object self) { return self.cast<const Map&>().target_positions(self); },
                             "the same meta-vertices on the target surface (N x 3; read-only view)")
      .def_property_readonly("faces", &Map::faces, "meta-mesh triangles (M x 3)")
      .def_property_readonly("source_faces", [](Map& m) { return m.face_location(false); },
                             "per meta-face, the source triangle (a row of the source's F) it lies in and its corners' barycentric weights there: (faces (M,), weights (M, 3, 3))")
      .def_property_readonly("target_faces", [](Map& m) { return m.face_location(true); },
                             "per meta-face, the target triangle it lies in and its corners' weights there: (faces (M,), weights (M, 3, 3))")
      .def_property_readonly("source_vertex", [](const Map& m) { return m.vertex_at(false); }, "per source vertex, its meta-vertex (-1: dropped as isolated)")
      .def_property_readonly("target_vertex", [](const Map& m) { return m.vertex_at(true); }, "per target vertex, its meta-vertex (-1: dropped as isolated)")
      .def_property_readonly("genus", [](const Map& m) { return m.m.genus; })
      .def_property_readonly("f_star", [](const Map& m) { return m.m.computed; }, "the induced map on H1, measured on the meta-mesh (rows: images of a1, b1, ...)")
      .def_property_readonly("f_star_predicted", [](const Map& m) { return m.m.predicted; })
      .def_property_readonly("certificate", &Map::certificate)
      .def_property_readonly("distortion", [](const Map& m) { return to_python(cli::distortion_json(m.m.distortion)); },
                             "symmetric Dirichlet, conformal and area distortion (mean, p95, max) as in report.json")
      .def_property_readonly("relaxed", [](const Map& m) { return m.m.relaxation.relaxed; })
      .def_property_readonly("landmark_error", [](const Map& m) { return py::array_t<double>(static_cast<py::ssize_t>(m.m.landmark_error.size()), m.m.landmark_error.data()); },
                             "per landmark: the distance from the map's image of its source vertex to its target vertex, over the target's bounding-box diagonal")
      .def_property_readonly("timings", &Map::timings, "seconds per stage")
      .def("morph", &Map::morph, py::arg("t"), "meta-vertex positions at (1 - t) source + t target")
      .def("transfer", [](Map& m, const py::array_t<double, py::array::c_style | py::array::forcecast>& v) { return m.transfer(v, false); }, py::arg("values"),
           "values per source vertex (n or n x k) carried to the target's vertices through the map (interpolated)")
      .def("transfer_back", [](Map& m, const py::array_t<double, py::array::c_style | py::array::forcecast>& v) { return m.transfer(v, true); }, py::arg("values"),
           "values per target vertex (n or n x k) carried back to the source's vertices through the inverse map (interpolated)")
      .def("locate_on_target", &Map::locate_on_target, py::arg("points"), py::arg("weights") = py::none(),
           "images on the target of points on the source, given as positions (n x 3, each taken to its closest point of the source) "
           "or as source faces (n,) with barycentric weights (n x 3): (target faces (n,), weights (n x 3))")
      .def("save", &Map::save, py::arg("dir"), py::kw_only(), py::arg("morph") = std::vector<double>{0.25, 0.5, 0.75},
           "write the command's files (report.json, metamesh.ply, morphs, coloured inputs, transfer.ply) into dir; inputs given as "
           "arrays are written there too (source.off, target.off), so `topomap verify dir` checks the map");

  module.def(
      "map",
      [](const py::object& va, const py::object& fa, const py::object& vb, const py::object& fb, int rotate, const py::object& homology,
         const py::object& features, bool relax, const std::string& homotopy, const py::object& landmarks) {
        if (homotopy != "bases" && homotopy != "auto") throw py::value_error("homotopy: expected 'bases' or 'auto', got '" + homotopy + "'");
        if (rotate < 0) throw py::value_error("rotate: expected a non-negative integer");
        return compute_map(va, fa, vb, fb, rotate, homology, features, relax, homotopy == "auto", landmarks);
      },
      py::arg("VA"), py::arg("FA"), py::arg("VB"), py::arg("FB"), py::kw_only(), py::arg("rotate") = 0, py::arg("homology") = py::none(),
      py::arg("features") = py::none(), py::arg("relax") = true, py::arg("homotopy") = "bases", py::arg("landmarks") = py::none(),
      "Map the source (VA, FA) onto the target (VB, FB) (arrays, or file paths with FA/FB None), as `topomap map` does: "
      "rotate (K), homology (a 2g x 2g symplectic matrix), features (the feature file's structure as dicts and lists), "
      "relax (False: the paper's construction), homotopy='auto', landmarks (soft correspondences, closed surfaces: an (n, 2) "
      "array of (source vertex, target vertex) numbers, or the landmark file's structure). Raises ValueError with the command's "
      "one-line reason.");
}
