#include "mesh/mesh_status.h"

namespace topomap::mesh {

std::string_view message(Status s) {
  switch (s) {
#define TOPOMAP_MESSAGE_CASE(name, text) \
  case Status::name:                     \
    return text;
    TOPOMAP_MESH_STATUSES(TOPOMAP_MESSAGE_CASE)
#undef TOPOMAP_MESSAGE_CASE
  }
  return "unknown status";
}

std::string_view name(Status s) {
  switch (s) {
#define TOPOMAP_NAME_CASE(n, text) \
  case Status::n:                  \
    return #n;
    TOPOMAP_MESH_STATUSES(TOPOMAP_NAME_CASE)
#undef TOPOMAP_NAME_CASE
  }
  return "Unknown";
}

std::string MeshIssue::describe() const {
  std::string out(message(status));
  if (!detail.empty()) out += ": " + detail;
  // Details may quote bytes of a corrupt file: keep the message one printable line.
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return out;
}

}  // namespace topomap::mesh
