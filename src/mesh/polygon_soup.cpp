#include "mesh/polygon_soup.h"

#include "mesh/format_prescan.h"
#include "mesh/memory_budget.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace topomap::mesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// CGAL's readers report problems on std::cerr; we turn them into statuses instead.
class SilenceStream {
 public:
  explicit SilenceStream(std::ostream& s) : stream_(s), old_(s.rdbuf(sink_.rdbuf())) {}
  ~SilenceStream() { stream_.rdbuf(old_); }
  SilenceStream(const SilenceStream&) = delete;
  SilenceStream& operator=(const SilenceStream&) = delete;

 private:
  std::ostream& stream_;
  std::ostringstream sink_;
  std::streambuf* old_;
};

}  // namespace

SoupReadResult read_polygon_soup(const std::filesystem::path& file) {
  SoupReadResult result;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    result.error = MeshIssue{Status::FileUnreadable,
                             std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"};
    return result;
  }
  if (std::ifstream probe(file, std::ios::binary); !probe) {
    result.error = MeshIssue{Status::FileUnreadable, "permission denied or I/O error"};
    return result;
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) {
    result.error = MeshIssue{Status::FileUnreadable, ec.message()};
    return result;
  }
  if (size == 0) {
    result.error = MeshIssue{Status::FileEmpty, ""};
    return result;
  }
  const std::string ext = lower_extension(file);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl") {
    result.error = MeshIssue{Status::UnsupportedFormat, "'" + ext + "'"};
    return result;
  }
  // Refused before anything is read in proportion to the file.
  if (const auto budget = memory_budget()) {
    const std::uintmax_t faces = internal::declared_faces(file, ext, size);
    if (faces > *budget / kLoadBytesPerFace) {
      const std::uint64_t need = faces < UINT64_MAX / kLoadBytesPerFace ? faces * kLoadBytesPerFace : UINT64_MAX;
      result.error = MeshIssue{Status::TooLarge, "about " + human_bytes(need) + " to read its " + std::to_string(faces) + " faces, " +
                                                     human_bytes(*budget) + " available (TOPOMAP_MEMORY_BUDGET sets the budget)"};
      return result;
    }
  }
  // STL (ASCII or binary) has no counts to check beforehand: its reader decides.
  const internal::Prescan scan = ext == ".off"   ? internal::prescan_off(file, size)
                                : ext == ".ply" ? internal::prescan_ply(file, size)
                                : ext == ".stl" ? internal::Prescan{}
                                                : internal::prescan_obj(file);
  if (scan.error) {
    result.error = scan.error;
    return result;
  }

  std::vector<K::Point_3> points;
  bool ok = false;
  try {
    SilenceStream quiet_err(std::cerr);
    SilenceStream quiet_out(std::cout);
    if (ext == ".obj" || ext == ".stl") {
      // STL stores every triangle's corners on their own; the reader merges equal points, so a
      // closed STL surface comes back connected (validate_soup then judges it as any soup).
      ok = CGAL::IO::read_polygon_soup(file.string(), points, result.soup.polygons, CGAL::parameters::verbose(false));
    } else {
      // OFF and PLY may carry vertex colours: read them too (what `topomap map` transfers).
      std::vector<CGAL::IO::Color> colors;
      std::ifstream in(file, std::ios::binary);
      const auto np = CGAL::parameters::verbose(false).vertex_color_output_iterator(std::back_inserter(colors));
      if (ext == ".off") {
        ok = CGAL::IO::read_OFF(in, points, result.soup.polygons, np);
      } else {
        std::vector<CGAL::IO::Color> face_colors;
        CGAL::IO::set_mode(in, CGAL::IO::BINARY);
        ok = CGAL::IO::read_PLY(in, points, result.soup.polygons, np.face_color_output_iterator(std::back_inserter(face_colors)));
      }
      if (ok && colors.size() == points.size())
        for (const CGAL::IO::Color& c : colors) result.vertex_colors.push_back({c.red(), c.green(), c.blue()});
    }
  } catch (const std::exception& e) {
    result.error = MeshIssue{Status::FileMalformed, e.what()};
    return result;
  }
  if (!ok) {
    result.error = scan.if_reader_fails;
    if (!result.error)
      result.error = MeshIssue{Status::FileMalformed, "the " + ext.substr(1) + " reader rejected it"};
    return result;
  }
  result.soup.points.reserve(points.size());
  for (const K::Point_3& p : points) result.soup.points.push_back({p.x(), p.y(), p.z()});
  return result;
}

}  // namespace topomap::mesh
