#pragma once
// Checks of a mesh file's structure that run before CGAL's reader sees it (internal to mesh/).
//
// CGAL's readers trust their input: a PLY property before any element, or a truncated colour in
// a COFF file, crashes them, and they refuse bad indices or non-finite numbers without saying
// why. These scans read the file once, cheaply, and either return the status to report or let
// the reader run. They never allocate in proportion to a declared (untrusted) count.
#include "mesh/mesh_status.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace topomap::mesh::internal {

struct Prescan {
  std::optional<MeshIssue> error;            // report this and do not run the reader
  std::optional<MeshIssue> if_reader_fails;  // the explanation to give if the reader fails
};

// ASCII OFF and its variants (COFF, NOFF, STOFF, 4OFF, ...), line by line: counts, numeric
// tokens, vertices per line, face indices in range. Binary OFF is left to the reader.
Prescan prescan_off(const std::filesystem::path& file, std::uintmax_t size);
// PLY: the header line by line, then declared sizes against the file (binary) or body (ASCII).
Prescan prescan_ply(const std::filesystem::path& file, std::uintmax_t size);
// OBJ: finite vertex coordinates, face indices referring to vertices defined so far.
Prescan prescan_obj(const std::filesystem::path& file);

// How many faces the file holds, from its header alone (OFF and PLY counts, a binary STL's
// triangle count), else estimated from its size (ASCII STL: a facet per 250 bytes; OBJ: a face
// per 30 bytes, about what the vertex and face lines of a triangle mesh take). 0 if unknown (a
// header that does not parse, or declares more faces than the file could hold: the prescan
// then says why).
std::uintmax_t declared_faces(const std::filesystem::path& file, const std::string& extension, std::uintmax_t size);

}  // namespace topomap::mesh::internal
