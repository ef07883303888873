#pragma once
// Reasons a mesh file is refused, each a distinct status with one fixed message.
//
// The table below is the only place a status and its message are written; the enum and the
// message lookup are both generated from it, so they cannot drift apart.
#include <string>
#include <string_view>

namespace topomap::mesh {

// X(Name, "fixed message")
#define TOPOMAP_MESH_STATUSES(X)                                                      \
  X(FileUnreadable, "cannot open file for reading")                                   \
  X(FileEmpty, "file is empty")                                                       \
  X(TooLarge, "mesh needs more memory than is available")                             \
  X(UnsupportedFormat, "unsupported file extension (expected .off, .obj, .ply or .stl)")    \
  X(FileTruncated, "file is truncated")                                               \
  X(FileMalformed, "file could not be parsed")                                        \
  X(NoFaces, "mesh has no faces")                                                     \
  X(InvalidVertexIndex, "face refers to a vertex that does not exist")                \
  X(NonFiniteCoordinate, "vertex has a non-finite coordinate")                        \
  X(DegeneratePolygon, "face has fewer than 3 vertices")                              \
  X(NonTriangleFaces, "mesh has faces that are not triangles (use --triangulate)")    \
  X(RepeatedVertexInFace, "face uses the same vertex more than once")                 \
  X(ZeroAreaFace, "face has zero area (its vertices are collinear)")                  \
  X(DuplicateFace, "two faces have the same vertices")                                \
  X(NonManifoldEdge, "edge is shared by more than two faces")                         \
  X(NonManifoldVertex, "vertex is non-manifold (its faces form several fans)")        \
  X(InconsistentOrientation, "faces are not consistently oriented")                   \
  X(NonOrientable, "surface is not orientable")                                       \
  X(MultipleComponents, "mesh has several connected components")

enum class Status {
#define TOPOMAP_ENUM_ENTRY(name, text) name,
  TOPOMAP_MESH_STATUSES(TOPOMAP_ENUM_ENTRY)
#undef TOPOMAP_ENUM_ENTRY
};

// The fixed message of a status.
std::string_view message(Status s);
// The status's name as written in the table ("NonManifoldEdge"), for JSON and logs.
std::string_view name(Status s);

// One reason to refuse an input: the status plus the offending element ("face 12: vertices 3, 7").
struct MeshIssue {
  Status status;
  std::string detail;  // names the first offending element by index; may be empty

  // "<fixed message>: <detail>" (or just the message).
  std::string describe() const;
};

}  // namespace topomap::mesh
