#include "exact/overlay_reference.h"

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_overlay_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <map>
#include <stdexcept>
#include <unordered_map>

namespace topomap::exact {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Geom = CGAL::Arr_segment_traits_2<K>;
using InDcel = CGAL::Arr_extended_dcel<Geom, std::uint32_t, std::uint32_t, std::uint32_t>;  // vertex, edge, face
using InArr = CGAL::Arrangement_2<Geom, InDcel>;
struct EdgeData {
  Support a{Support::Face, kNone}, b{Support::Face, kNone};
};
struct FaceData {
  std::uint32_t a = kNone, b = kNone;
};
using OutDcel = CGAL::Arr_extended_dcel<Geom, MetaVertex, EdgeData, FaceData>;
using OutArr = CGAL::Arrangement_2<Geom, OutDcel>;

std::uint64_t key(std::uint32_t a, std::uint32_t b) { return std::uint64_t(a) << 32 | b; }

void build(const PlanarTriangulation& t, InArr& arr) {
  const TriangulationTopology topo(t);
  std::vector<Geom::X_monotone_curve_2> segments;
  segments.reserve(topo.edges());
  for (std::uint32_t e = 0; e < topo.edges(); ++e) {
    const auto [u, v] = topo.edge_vertices(e);
    segments.emplace_back(K::Point_2(t.points[u].x, t.points[u].y), K::Point_2(t.points[v].x, t.points[v].y));
  }
  CGAL::insert_non_intersecting_curves(arr, segments.begin(), segments.end());
  std::map<std::pair<double, double>, std::uint32_t> index;
  for (std::uint32_t v = 0; v < t.points.size(); ++v) index[{t.points[v].x, t.points[v].y}] = v;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    auto it = index.find({CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())});
    if (it == index.end()) throw std::logic_error("overlay_reference: arrangement vertex not in the input");
    v->set_data(it->second);
  }
  std::unordered_map<std::uint64_t, std::uint32_t> edge_of, face_of;
  for (std::uint32_t e = 0; e < topo.edges(); ++e)
    edge_of[key(topo.edge_vertices(e)[0], topo.edge_vertices(e)[1])] = e;
  for (std::uint32_t h = 0; h < topo.halfedges(); ++h) face_of[key(topo.source(h), topo.target(h))] = topo.face(h);
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) {
    const std::uint32_t u = h->source()->data(), v = h->target()->data();
    h->set_data(edge_of.at(key(std::min(u, v), std::max(u, v))));
  }
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) {
      f->set_data(kNone);
      continue;
    }
    auto h = f->outer_ccb();
    f->set_data(face_of.at(key(h->source()->data(), h->target()->data())));
  }
}

class ProvenanceTraits : public CGAL::_Arr_default_overlay_traits_base<InArr, InArr, OutArr> {
 public:
  void create_vertex(Vertex_handle_A a, Vertex_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::Both, a->data(), b->data()});
  }
  void create_vertex(Vertex_handle_A a, Halfedge_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::AVertexOnBEdge, a->data(), b->data()});
  }
  void create_vertex(Vertex_handle_A a, Face_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::AVertexInBFace, a->data(), b->data()});
  }
  void create_vertex(Halfedge_handle_A a, Vertex_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::BVertexOnAEdge, a->data(), b->data()});
  }
  void create_vertex(Face_handle_A a, Vertex_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::BVertexInAFace, a->data(), b->data()});
  }
  void create_vertex(Halfedge_handle_A a, Halfedge_handle_B b, Vertex_handle_R v) const override {
    v->set_data({MetaVertexKind::Crossing, a->data(), b->data()});
  }
  void create_edge(Halfedge_handle_A a, Halfedge_handle_B b, Halfedge_handle_R e) const override {
    set(e, {Support::Edge, a->data()}, {Support::Edge, b->data()});
  }
  void create_edge(Halfedge_handle_A a, Face_handle_B b, Halfedge_handle_R e) const override {
    set(e, {Support::Edge, a->data()}, {Support::Face, b->data()});
  }
  void create_edge(Face_handle_A a, Halfedge_handle_B b, Halfedge_handle_R e) const override {
    set(e, {Support::Face, a->data()}, {Support::Edge, b->data()});
  }
  void create_face(Face_handle_A a, Face_handle_B b, Face_handle_R f) const override { f->set_data({a->data(), b->data()}); }

 private:
  static void set(Halfedge_handle_R e, Support a, Support b) {
    e->set_data({a, b});
    e->twin()->set_data({a, b});
  }
};

}  // namespace

Overlay overlay_reference(const PlanarTriangulation& a, const PlanarTriangulation& b) {
  InArr arr_a, arr_b;
  build(a, arr_a);
  build(b, arr_b);
  OutArr result;
  const ProvenanceTraits traits;
  CGAL::overlay(arr_a, arr_b, result, traits);

  Overlay o;
  std::unordered_map<const void*, std::uint32_t> index;
  index.reserve(result.number_of_vertices());
  for (auto v = result.vertices_begin(); v != result.vertices_end(); ++v) {
    index[&*v] = static_cast<std::uint32_t>(o.vertices.size());
    o.vertices.push_back(v->data());
  }
  const TriangulationTopology ta(a), tb(b);
  // Whether the arrangement edge runs along its supporting input edge's canonical direction.
  auto forward = [](const TriangulationTopology& t, const Support& s, const K::Point_2& from, const K::Point_2& to) {
    if (s.kind != Support::Edge) return std::uint8_t{0};
    const Point2 &p0 = t.point(t.edge_vertices(s.id)[0]), &p1 = t.point(t.edge_vertices(s.id)[1]);
    return std::uint8_t{CGAL::compare_xy(from, to) == CGAL::compare_xy(K::Point_2(p0.x, p0.y), K::Point_2(p1.x, p1.y))};
  };
  for (auto e = result.edges_begin(); e != result.edges_end(); ++e) {
    const auto& from = e->source()->point();
    const auto& to = e->target()->point();
    o.edges.push_back({index.at(&*e->source()), index.at(&*e->target()), e->data().a, e->data().b,
                       forward(ta, e->data().a, from, to), forward(tb, e->data().b, from, to)});
  }
  for (auto f = result.faces_begin(); f != result.faces_end(); ++f) {
    if (f->is_unbounded() || f->data().a == kNone || f->data().b == kNone) continue;
    MetaFace mf{f->data().a, f->data().b, static_cast<std::uint32_t>(o.face_vertices.size()), 0};
    auto h = f->outer_ccb(), start = h;
    do {
      o.face_vertices.push_back(index.at(&*h->source()));
      ++mf.size;
    } while (++h != start);
    o.faces.push_back(mf);
  }
  return o;
}

}  // namespace topomap::exact
