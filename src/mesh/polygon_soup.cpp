#include "mesh/polygon_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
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

// Reads whitespace-separated tokens, skipping '#' comments to the end of the line.
class Tokens {
 public:
  explicit Tokens(std::istream& in) : in_(in) {}
  bool next(std::string& tok) {
    tok.clear();
    int c;
    while ((c = in_.get()) != EOF) {
      if (c == '#') {
        while ((c = in_.get()) != EOF && c != '\n') {
        }
        if (!tok.empty()) return true;
        continue;
      }
      if (std::isspace(c)) {
        if (!tok.empty()) return true;
        continue;
      }
      tok.push_back(static_cast<char>(c));
    }
    return !tok.empty();
  }

 private:
  std::istream& in_;
};

bool parse_count(const std::string& s, unsigned long long& out) {
  if (s.empty() || s.size() > 19 || !std::all_of(s.begin(), s.end(), ::isdigit)) return false;
  out = std::stoull(s);
  return true;
}

// What a scan of the file found before CGAL's reader runs: an error to report at once (a header
// whose counts cannot fit in the file, a non-finite coordinate), and the explanation to give if
// the reader then fails (the body holds fewer numbers than the header promises: truncated).
struct Prescan {
  std::optional<MeshIssue> error;
  std::optional<MeshIssue> if_reader_fails;
};

// False for tokens that parse to infinity or NaN ("nan", "inf", "1e999"); the readers would
// only say they could not parse them.
bool finite_number(const std::string& tok) {
  char* end = nullptr;
  const double d = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() || std::isfinite(d);
}

// OBJ: the vertex lines' coordinates must be finite numbers.
Prescan prescan_obj(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line, kw, tok;
  std::size_t vertex = 0;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'v' || !std::isspace(static_cast<unsigned char>(line[1]))) continue;
    std::istringstream ls(line);
    ls >> kw;
    for (int i = 0; i < 3 && ls >> tok; ++i)
      if (!finite_number(tok))
        return {MeshIssue{Status::NonFiniteCoordinate, "vertex " + std::to_string(vertex) + " ('" + tok + "')"}, {}};
    ++vertex;
  }
  return {};
}

std::string counts_text(unsigned long long nv, unsigned long long nf) {
  return "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces";
}


// ASCII OFF: the header's counts against the file size and what the body holds.
Prescan prescan_off(const std::filesystem::path& file, std::uintmax_t size) {
  std::string first_line;
  {
    std::ifstream head(file, std::ios::binary);
    std::getline(head, first_line);
  }
  if (first_line.find("BINARY") != std::string::npos) return {};  // sized by the reader
  std::ifstream in(file, std::ios::binary);
  Tokens tokens(in);
  std::string tok;
  if (!tokens.next(tok) || tok != "OFF") return {};  // COFF, NOFF, 4OFF...: extra values per vertex
  unsigned long long nv = 0, nf = 0, ne = 0;
  std::string a, b, c;
  if (!tokens.next(a) || !tokens.next(b) || !tokens.next(c) || !parse_count(a, nv) ||
      !parse_count(b, nf) || !parse_count(c, ne))
    return {MeshIssue{Status::FileMalformed, "OFF header does not give vertex, face and edge counts"}, {}};
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face at least 6 ("2 0 1\n").
  if (6ull * nv + 6ull * nf > size)
    return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " +
                                                 std::to_string(size) + " bytes"}, {}};
  unsigned long long body = 0;
  while (tokens.next(tok)) {
    if (body < 3ull * nv && !finite_number(tok))
      return {MeshIssue{Status::NonFiniteCoordinate,
                        "vertex " + std::to_string(body / 3) + " ('" + tok + "')"}, {}};
    ++body;
  }
  Prescan out;
  if (body < 3ull * nv + 4ull * nf)
    out.if_reader_fails = MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but holds only " +
                                                               std::to_string(body) + " numbers after the header"};
  return out;
}

std::size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// PLY: the declared elements against the file size (binary) or the body's number count (ASCII).
Prescan prescan_ply(const std::filesystem::path& file, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return {};
  bool ascii = false;
  struct Element {
    std::string name;
    unsigned long long count = 0;
    std::size_t min_record = 0;  // bytes (binary) or numbers (ASCII) per record, at least
  };
  std::vector<Element> elements;
  bool ended = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
    } else if (kw == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      if (!parse_count(count, e.count))
        return {MeshIssue{Status::FileMalformed, "PLY element '" + e.name + "' has no valid count"}, {}};
      elements.push_back(e);
    } else if (kw == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type;
        // A face needs at least 3 indices; other lists may be empty.
        const std::size_t items = elements.back().name == "face" ? 3 : 0;
        elements.back().min_record += ascii ? 1 + items : ply_type_size(count_type) + items * ply_type_size(item_type);
      } else {
        elements.back().min_record += ascii ? 1 : ply_type_size(type);
      }
    } else if (kw == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) return {MeshIssue{Status::FileTruncated, "PLY header has no end_header line"}, {}};
  unsigned long long nv = 0, nf = 0, need = 0;
  for (const Element& e : elements) {
    if (e.name == "vertex") nv = e.count;
    if (e.name == "face") nf = e.count;
    need += e.count * e.min_record;
  }
  if (!ascii) {
    const auto header = static_cast<std::uintmax_t>(in.tellg());
    if (header + need > size)
      return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " +
                                                   std::to_string(size - header) + " bytes after the header"}, {}};
    return {};
  }
  if (2 * need > size)
    return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " +
                                                 std::to_string(size) + " bytes"}, {}};
  Tokens tokens(in);
  std::string tok;
  unsigned long long body = 0;
  while (tokens.next(tok)) ++body;
  Prescan out;
  if (body < need)
    out.if_reader_fails = MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but holds only " +
                                                               std::to_string(body) + " numbers after the header"};
  return out;
}

// When a reader rejects a file whose counts add up, the usual reason is a face index out of
// range, which CGAL's OFF and OBJ readers refuse without saying so. Find the first such face.
std::optional<MeshIssue> find_bad_index(const std::filesystem::path& file, const std::string& ext) {
  std::ifstream in(file, std::ios::binary);
  auto bad = [](std::size_t face, long long index, std::size_t nv) {
    return MeshIssue{Status::InvalidVertexIndex, "face " + std::to_string(face) + " uses vertex " +
                                                     std::to_string(index) + " but there are " +
                                                     std::to_string(nv) + " vertices"};
  };
  std::string line;
  std::size_t face = 0;
  if (ext == ".obj") {
    std::size_t nv = 0;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string kw, tok;
      ls >> kw;
      if (kw == "v") ++nv;
      if (kw != "f") continue;
      while (ls >> tok) {
        const long long i = std::atoll(tok.c_str());  // "12/4/7" -> 12; negative: relative
        const long long zero_based = i > 0 ? i - 1 : static_cast<long long>(nv) + i;
        if (i == 0 || zero_based < 0 || zero_based >= static_cast<long long>(nv))
          return bad(face, i > 0 ? i - 1 : i, nv);
      }
      ++face;
    }
    return std::nullopt;
  }
  // ASCII OFF: header, counts, nv vertex lines, then faces "k i1 ... ik [colour]".
  Tokens tokens(in);
  std::string tok, a, b, c;
  unsigned long long nv = 0, nf = 0, ne = 0;
  if (!tokens.next(tok) || tok != "OFF" || !tokens.next(a) || !tokens.next(b) || !tokens.next(c) ||
      !parse_count(a, nv) || !parse_count(b, nf) || !parse_count(c, ne))
    return std::nullopt;
  for (unsigned long long i = 0; i < 3 * nv; ++i)
    if (!tokens.next(tok)) return std::nullopt;
  while (face < nf && std::getline(in, line)) {
    std::istringstream ls(line.substr(0, line.find('#')));
    long long k = 0;
    if (!(ls >> k)) continue;
    for (long long j = 0; j < k; ++j) {
      long long index = 0;
      if (!(ls >> index)) return std::nullopt;
      if (index < 0 || static_cast<unsigned long long>(index) >= nv) return bad(face, index, nv);
    }
    ++face;
  }
  return std::nullopt;
}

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
  if (ext != ".off" && ext != ".obj" && ext != ".ply") {
    result.error = MeshIssue{Status::UnsupportedFormat, "'" + ext + "'"};
    return result;
  }
  const Prescan scan = ext == ".off"   ? prescan_off(file, size)
                      : ext == ".ply" ? prescan_ply(file, size)
                                      : prescan_obj(file);
  if (scan.error) {
    result.error = scan.error;
    return result;
  }

  std::vector<K::Point_3> points;
  bool ok = false;
  try {
    SilenceStream quiet_err(std::cerr);
    SilenceStream quiet_out(std::cout);
    ok = CGAL::IO::read_polygon_soup(file.string(), points, result.soup.polygons,
                                     CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    result.error = MeshIssue{Status::FileMalformed, e.what()};
    return result;
  }
  if (!ok) {
    result.error = scan.if_reader_fails;
    if (!result.error && ext != ".ply") result.error = find_bad_index(file, ext);
    if (!result.error)
      result.error = MeshIssue{Status::FileMalformed, "the " + ext.substr(1) + " reader rejected it"};
    return result;
  }
  result.soup.points.reserve(points.size());
  for (const K::Point_3& p : points) result.soup.points.push_back({p.x(), p.y(), p.z()});
  return result;
}

}  // namespace topomap::mesh
