#include "mesh/format_prescan.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace topomap::mesh::internal {
namespace {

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

// False for tokens that parse to infinity or NaN ("nan", "inf", "1e999"); the readers would
// only say they could not parse them.
bool finite_number(const std::string& tok) {
  char* end = nullptr;
  const double d = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() || std::isfinite(d);
}

std::string counts_text(unsigned long long nv, unsigned long long nf) {
  return "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces";
}


MeshIssue bad_index(std::size_t face, long long index, std::size_t nv) {
  return MeshIssue{Status::InvalidVertexIndex, "face " + std::to_string(face) + " uses vertex " +
                                                   std::to_string(index) + " but there are " +
                                                   std::to_string(nv) + " vertices"};
}

}  // namespace

// OBJ: vertex coordinates must be finite numbers; face indices (1-based, or negative relative
// to the vertices so far) must name an existing vertex.
Prescan prescan_obj(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line, kw, tok;
  std::size_t nv = 0, face = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    if (!(ls >> kw)) continue;
    if (kw == "v") {
      for (int i = 0; i < 3 && ls >> tok; ++i)
        if (!finite_number(tok))
          return {MeshIssue{Status::NonFiniteCoordinate, "vertex " + std::to_string(nv) + " ('" + tok + "')"}, {}};
      ++nv;
    } else if (kw == "f") {
      while (ls >> tok) {
        const long long i = std::atoll(tok.c_str());  // "12/4/7" -> 12
        const long long zero_based = i > 0 ? i - 1 : static_cast<long long>(nv) + i;
        if (i == 0 || zero_based < 0 || zero_based >= static_cast<long long>(nv))
          return {{}, bad_index(face, i > 0 ? i - 1 : i, nv)};
      }
      ++face;
    }
  }
  return {};
}

// A parsed OFF header keyword: which optional per-vertex values follow the coordinates.
struct OffVariant {
  bool texture = false, colour = false, normal = false, four = false;
  std::size_t fixed_numbers() const { return (four ? 4 : 3) + (normal ? 3 : 0) + (texture ? 2 : 0); }
};

std::optional<OffVariant> parse_off_keyword(const std::string& k) {
  if (k.size() < 3 || k.compare(k.size() - 3, 3, "OFF") != 0) return std::nullopt;
  OffVariant v;
  std::string prefix = k.substr(0, k.size() - 3);
  auto take = [&](const std::string& p) {
    if (prefix.rfind(p, 0) != 0) return false;
    prefix.erase(0, p.size());
    return true;
  };
  v.texture = take("ST");
  v.colour = take("C");
  v.normal = take("N");
  v.four = take("4");
  if (!prefix.empty()) return std::nullopt;  // nOFF (dimension n) and unknown variants
  return v;
}

bool is_number(const std::string& tok) {
  char* end = nullptr;
  std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && end == tok.c_str() + tok.size();  // all of it (a NUL inside is not the end)
}

bool is_index(const std::string& tok, long long& out) {
  if (tok.empty() || tok.size() > 18) return false;
  std::size_t i = tok[0] == '-' ? 1 : 0;
  if (i == tok.size()) return false;
  for (std::size_t j = i; j < tok.size(); ++j)
    if (!std::isdigit(static_cast<unsigned char>(tok[j]))) return false;
  out = std::stoll(tok);
  return true;
}

// The tokens of the next non-blank line (comments removed; the line as written in `raw`); false
// at end of file.
bool next_line_tokens(std::istream& in, std::vector<std::string>& out, std::size_t& line_no, std::string* raw = nullptr) {
  std::string scratch;
  std::string& line = raw ? *raw : scratch;
  while (std::getline(in, line)) {
    ++line_no;
    // CGAL's reader stops a number at a NUL byte (and then reads past the line's values, which
    // the fuzzer found); no ASCII mesh holds one: such a line gives a token that is no number
    // (shown with a '?' for the byte).
    std::replace(line.begin(), line.end(), '\0', '?');
    std::istringstream ls(line.substr(0, line.find('#')));
    out.clear();
    for (std::string t; ls >> t;) out.push_back(t);
    if (!out.empty()) return true;
  }
  return false;
}

// CGAL's OFF scanners convert colour values to unsigned char and a single value to an index
// into a colour map, unchecked (out of range, that is undefined behaviour the fuzzer found),
// reading them as 0..1 floats once any has a fraction (or, on one path, a '.'): a colour is one
// integer 0..255 (a map index) or up to four values, integers 0..255 or, if any is written with
// a '.' or a fraction, all 0..1.
bool colour_in_range(const std::vector<std::string>& t, std::size_t first, std::size_t count) {
  const std::size_t n = std::min<std::size_t>(count, 3);
  std::vector<double> v;
  bool fractional = false;
  for (std::size_t i = first; i < first + n; ++i) {
    v.push_back(std::strtod(t[i].c_str(), nullptr));
    fractional = fractional || t[i].find('.') != std::string::npos || std::floor(v.back()) != v.back();
  }
  if (n == 1 && fractional) return false;
  return std::all_of(v.begin(), v.end(), [&](double x) { return x >= 0 && x <= (fractional ? 1.0 : 255.0); });
}

Prescan prescan_off(const std::filesystem::path& file, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> t;
  std::size_t line_no = 0;
  auto malformed = [&](const std::string& why) {
    return Prescan{MeshIssue{Status::FileMalformed, "line " + std::to_string(line_no) + ": " + why}, {}};
  };
  std::string header;
  if (!next_line_tokens(in, t, line_no, &header)) return malformed("no OFF header");
  const std::optional<OffVariant> variant = parse_off_keyword(t[0]);
  // CGAL's reader ends the keyword at its first non-alphanumeric character and drops that
  // character: "OFF#3 1 0" is a comment to this scan but counts to CGAL, which then read other
  // numbers as faces (a negative vertex count, undefined behaviour the fuzzer found).
  const std::size_t keyword_end = header.find(t[0]) + t[0].size();
  if (variant && keyword_end < header.size() && header[keyword_end] == '#')
    return malformed("'" + t[0] + "' is followed by '#' without a space (a comment must be set apart from the keyword)");
  // CGAL's reader takes other first lines too, and then converts negative indices to unsigned
  // ones (undefined behaviour the fuzzer found): only the variants checked below go on.
  if (!variant)
    return malformed("'" + t[0].substr(0, 32) + "' is not an OFF header (OFF, COFF, NOFF, STOFF, 4OFF and their combinations)");
  // CGAL's binary OFF reader trusts its counts (a count of 3.6 * 10^9 overflowed its
  // estimate of the halfedges, undefined behaviour the fuzzer found; a face's vertex count sizes
  // an allocation before it is read), and no mesh here or in the libcgal-demo set is one.
  if (t.size() > 1 && t[1] == "BINARY") return malformed("binary OFF is not read: write it as ASCII OFF, or as PLY (ASCII or binary)");
  std::vector<std::string> counts(t.begin() + 1, t.end());
  if (counts.empty() && !next_line_tokens(in, counts, line_no)) return malformed("no vertex and face counts");
  unsigned long long nv = 0, nf = 0, ne = 0;
  if (counts.size() < 2 || !parse_count(counts[0], nv) || !parse_count(counts[1], nf) ||
      (counts.size() > 2 && !parse_count(counts[2], ne)))
    return malformed("header does not give vertex and face counts");
  // CGAL reads the three counts as a stream and the records line by line: with two counts, or
  // more than three values, the two readers disagree on which line is which record (a colour
  // read out of bounds, which the fuzzer found).
  if (counts.size() != 3)
    return malformed("the counts line has " + std::to_string(counts.size()) +
                     " values, expected 3: vertices, faces and edges (the edge count may be 0)");
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face at least 6 ("2 0 1\n").
  if (6ull * nv + 6ull * nf > size)
    return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " + std::to_string(size) + " bytes"}, {}};
  const std::size_t fixed = variant->fixed_numbers();
  const std::size_t max_extra = variant->colour ? 4 : 0;
  for (unsigned long long v = 0; v < nv; ++v) {
    if (!next_line_tokens(in, t, line_no))
      return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but ends after " + std::to_string(v) + " vertices"}, {}};
    if (t.size() < fixed || t.size() > fixed + max_extra)
      return malformed("vertex " + std::to_string(v) + " has " + std::to_string(t.size()) + " numbers, expected " +
                       std::to_string(fixed) + (max_extra ? " plus a colour" : ""));
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!is_number(t[i])) return malformed("vertex " + std::to_string(v) + ": '" + t[i].substr(0, 32) + "' is not a number");
      if (i < 3 && !finite_number(t[i]))
        return {MeshIssue{Status::NonFiniteCoordinate, "vertex " + std::to_string(v) + " ('" + t[i] + "')"}, {}};
    }
    // The colour follows the coordinates and normals (a texture pair comes last).
    const std::size_t colour_at = (variant->four ? 4 : 3) + (variant->normal ? 3 : 0);
    // CGAL's scanner reads one colour value or three whatever the line holds (out of bounds
    // with none or two, which the fuzzer found): a COFF vertex has 1, 3 or 4.
    if (variant->colour && t.size() - fixed != 1 && t.size() - fixed != 3 && t.size() - fixed != 4)
      return malformed("vertex " + std::to_string(v) + " has " + std::to_string(t.size() - fixed) +
                       " colour values, expected 1, 3 or 4 in a coloured OFF");
    if (t.size() > fixed && !colour_in_range(t, colour_at, t.size() - fixed))
      return malformed("vertex " + std::to_string(v) + ": colour values out of range (one index 0..255, or 0..255 integers, or 0..1)");
  }
  std::optional<unsigned long long> coloured_face;
  for (unsigned long long f = 0; f < nf; ++f) {
    if (!next_line_tokens(in, t, line_no))
      return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but ends after " + std::to_string(f) + " faces"}, {}};
    long long k = 0;
    if (!is_index(t[0], k) || k < 1) return malformed("face " + std::to_string(f) + " does not start with its vertex count");
    if (t.size() < 1 + static_cast<std::size_t>(k) || t.size() > 1 + static_cast<std::size_t>(k) + 4)
      return malformed("face " + std::to_string(f) + " declares " + std::to_string(k) + " vertices but the line has " +
                       std::to_string(t.size() - 1) + " values");
    for (std::size_t i = 1; i < t.size(); ++i) {
      long long index = 0;
      if (i <= static_cast<std::size_t>(k)) {
        if (!is_index(t[i], index)) return malformed("face " + std::to_string(f) + ": '" + t[i].substr(0, 32) + "' is not an index");
        if (index < 0 || static_cast<unsigned long long>(index) >= nv) return {bad_index(f, index, nv), {}};
      } else if (!is_number(t[i])) {
        return malformed("face " + std::to_string(f) + ": colour value '" + t[i].substr(0, 32) + "' is not a number");
      }
    }
    // A face's colour too is read as one value or three whatever the line holds, and in a
    // coloured OFF, once one face has a colour, for every face after it (reading a face without
    // one out of the last line's values, which the fuzzer found).
    const std::size_t face_colour = t.size() - 1 - static_cast<std::size_t>(k);
    if (face_colour == 2)
      return malformed("face " + std::to_string(f) + " has 2 colour values, expected 1, 3 or 4");
    if (variant->colour && face_colour == 0 && coloured_face)
      return malformed("face " + std::to_string(f) + " has no colour, but face " + std::to_string(*coloured_face) +
                       " before it has one (in a coloured OFF, every face after a coloured one needs a colour)");
    if (face_colour > 0 && !coloured_face) coloured_face = f;
    if (face_colour > 0 && !colour_in_range(t, 1 + k, face_colour))
      return malformed("face " + std::to_string(f) + ": colour values out of range (one index 0..255, or 0..255 integers, or 0..1)");
  }
  return {};
}

namespace {
std::size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
bool ply_signed(const std::string& t) { return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32"; }

struct PlyProperty {
  bool list = false;
  std::string type;       // the value's type, or a list's count type
  std::string item_type;  // a list's item type
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
  std::size_t min_record = 0;  // bytes (binary) or numbers (ASCII) per record, at least
};

// A binary list count: `bytes` bytes in the file's byte order, signed or not; -1 when it is negative.
long long binary_count(const unsigned char* b, std::size_t bytes, bool big_endian, bool is_signed) {
  unsigned long long u = 0;
  for (std::size_t i = 0; i < bytes; ++i) u |= static_cast<unsigned long long>(b[big_endian ? bytes - 1 - i : i]) << (8 * i);
  if (is_signed && (u >> (8 * bytes - 1)) & 1) return -1;
  return static_cast<long long>(u);
}

// Walks a PLY body record by record: CGAL's reader sizes each list by its count before reading
// it (a count of 1.7e9 in a small file is an allocation of gigabytes, which the fuzzer found), so
// every list count must be a non-negative integer the rest of the file can hold. ASCII bodies
// also get their number of values counted (`body`).
std::optional<MeshIssue> walk_ply_body(std::istream& in, const std::vector<PlyElement>& elements, bool ascii, bool big_endian,
                                       std::uintmax_t size, unsigned long long& body) {
  auto bad_list = [](const PlyElement& e, unsigned long long r, const std::string& why) {
    return MeshIssue{Status::FileMalformed, "PLY " + e.name.substr(0, 32) + " " + std::to_string(r) + ": " + why};
  };
  body = 0;
  if (ascii) {
    Tokens tokens(in);
    std::string tok;
    bool more = true;
    for (const PlyElement& e : elements)
      for (unsigned long long r = 0; r < e.count && more && !e.properties.empty(); ++r)
        for (const PlyProperty& p : e.properties) {
          if (!(more = tokens.next(tok))) break;
          ++body;
          if (!p.list) continue;
          unsigned long long n = 0;
          if (!parse_count(tok, n) || n > size / 2)
            return bad_list(e, r, "list size '" + tok.substr(0, 32) + "' is not a count the file can hold");
          for (unsigned long long i = 0; i < n && (more = tokens.next(tok)); ++i) ++body;
          if (!more) break;
        }
    while (tokens.next(tok)) ++body;
    return std::nullopt;
  }
  std::uintmax_t at = static_cast<std::uintmax_t>(in.tellg()), skip = 0;  // read up to `at`, then `skip` bytes to pass over
  unsigned char buf[8];
  for (const PlyElement& e : elements) {
    if (std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.list; })) {
      skip += e.count * e.min_record;  // fixed-size records: sized against the file already
      continue;
    }
    for (unsigned long long r = 0; r < e.count; ++r)
      for (const PlyProperty& p : e.properties) {
        const std::size_t bytes = ply_type_size(p.type);
        if (!p.list) {
          skip += bytes;
          continue;
        }
        if (at + skip + bytes > size || !in.ignore(static_cast<std::streamsize>(skip)) ||
            !in.read(reinterpret_cast<char*>(buf), static_cast<std::streamsize>(bytes)))
          return MeshIssue{Status::FileTruncated, "the file ends inside PLY " + e.name.substr(0, 32) + " " + std::to_string(r)};
        at += skip + bytes;
        skip = 0;
        const long long n = binary_count(buf, bytes, big_endian, ply_signed(p.type));
        const std::uintmax_t item = ply_type_size(p.item_type);
        if (n < 0 || static_cast<std::uintmax_t>(n) > (size - at) / item)
          return bad_list(e, r, "list size " + std::to_string(n) + " does not fit in the " + std::to_string(size - at) + " bytes left");
        skip = static_cast<std::uintmax_t>(n) * item;
      }
  }
  return std::nullopt;
}
}  // namespace

// PLY: the declared elements against the file size (binary) or the body's number count (ASCII),
// then the body walked record by record (list sizes).
Prescan prescan_ply(const std::filesystem::path& file, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return {};
  // CGAL's reader also takes a first line with other text around "ply" (and then crashes on
  // the header after it, which the fuzzer found): the first line is "ply" alone.
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  if (line != "ply")
    return {MeshIssue{Status::FileMalformed, "the first line is '" + line.substr(0, 32) + "', not 'ply'"}, {}};
  bool ascii = false, big_endian = false;
  std::vector<PlyElement> elements;
  bool ended = false;
  // CGAL's PLY reader trusts the header (a property before any element crashes it), so the
  // header is checked line by line here first.
  auto malformed = [](std::size_t n, const std::string& why) {
    return Prescan{MeshIssue{Status::FileMalformed, "PLY header line " + std::to_string(n) + ": " + why}, {}};
  };
  bool has_format = false;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string kw, extra;
    ls >> kw;
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      std::string f, version;
      ls >> f >> version;
      if (f != "ascii" && f != "binary_little_endian" && f != "binary_big_endian")
        return malformed(n, "unknown format '" + f + "'");
      // CGAL's reader and this scan would read a body by different format lines (binary
      // counts out of ASCII text, which took the reader forever: the fuzzer found it).
      if (has_format) return malformed(n, "a second format line");
      if (!elements.empty()) return malformed(n, "the format line comes after an element");  // records are sized by it
      ascii = f == "ascii";
      big_endian = f == "binary_big_endian";
      has_format = true;
    } else if (kw == "element") {
      PlyElement e;
      std::string count;
      ls >> e.name >> count;
      if (e.name.empty() || !parse_count(count, e.count))
        return malformed(n, "element '" + e.name + "' has no valid count");
      if (std::any_of(elements.begin(), elements.end(), [&](const PlyElement& o) { return o.name == e.name; }))
        return malformed(n, "element '" + e.name.substr(0, 32) + "' declared twice");
      elements.push_back(e);
    } else if (kw == "property") {
      if (elements.empty()) return malformed(n, "property before any element");
      std::string type, prop;
      ls >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> prop;
        if (!ply_type_size(count_type) || !ply_type_size(item_type) || prop.empty())
          return malformed(n, "bad list property");
        if (count_type.find("float") != std::string::npos || count_type == "double")
          return malformed(n, "list '" + prop.substr(0, 32) + "' has a non-integer size type '" + count_type + "'");
        elements.back().properties.push_back({true, count_type, item_type});
        // A face needs at least 3 indices; other lists may be empty.
        const std::size_t items = elements.back().name == "face" ? 3 : 0;
        elements.back().min_record +=
            ascii ? 1 + items : ply_type_size(count_type) + items * ply_type_size(item_type);
      } else {
        ls >> prop;
        if (!ply_type_size(type) || prop.empty()) return malformed(n, "bad property '" + type + "'");
        elements.back().properties.push_back({false, type, {}});
        elements.back().min_record += ascii ? 1 : ply_type_size(type);
      }
    } else if (kw == "end_header") {
      ended = true;
      break;
    } else {
      return malformed(n, "unknown keyword '" + kw.substr(0, 32) + "'");
    }
  }
  if (ended && !has_format) return malformed(1, "no format line");
  // An element of records with nothing in them: CGAL's reader counts through them all (a
  // 4 * 10^17 count took it forever, which the fuzzer found).
  for (const PlyElement& e : elements)
    if (e.count > 0 && e.properties.empty())
      return {MeshIssue{Status::FileMalformed, "PLY element '" + e.name.substr(0, 32) + "' declares " + std::to_string(e.count) + " records but no properties"}, {}};
  if (!ended) return {MeshIssue{Status::FileTruncated, "PLY header has no end_header line"}, {}};
  unsigned long long nv = 0, nf = 0, need = 0;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") nv = e.count;
    if (e.name == "face") nf = e.count;
    if (e.min_record && e.count > (std::numeric_limits<unsigned long long>::max() / 2) / e.min_record)
      return {MeshIssue{Status::FileTruncated, "PLY " + e.name.substr(0, 32) + " declares " + std::to_string(e.count) + " records, more than any file holds"}, {}};
    need = std::min<unsigned long long>(need + e.count * e.min_record, size + 1);  // more than the file is all that matters
  }
  if (!ascii) {
    const auto header = static_cast<std::uintmax_t>(in.tellg());
    if (header + need > size)
      return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " +
                                                   std::to_string(size - header) + " bytes after the header"}, {}};
    unsigned long long unused = 0;
    if (auto issue = walk_ply_body(in, elements, false, big_endian, size, unused)) return {issue, {}};
    return {};
  }
  if (2 * need > size)
    return {MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but has only " +
                                                 std::to_string(size) + " bytes"}, {}};
  unsigned long long body = 0;
  if (auto issue = walk_ply_body(in, elements, true, big_endian, size, body)) return {issue, {}};
  Prescan out;
  if (body < need)
    out.if_reader_fails = MeshIssue{Status::FileTruncated, counts_text(nv, nf) + " but holds only " +
                                                               std::to_string(body) + " numbers after the header"};
  return out;
}

std::uintmax_t declared_faces(const std::filesystem::path& file, const std::string& extension, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  if (extension == ".stl") {
    unsigned char h[84] = {};
    if (size >= 84 && in.read(reinterpret_cast<char*>(h), 84)) {
      const std::uintmax_t n = h[80] | h[81] << 8 | h[82] << 16 | static_cast<std::uintmax_t>(h[83]) << 24;
      if (84 + 50 * n == size) return n;
    }
    return size / 250;
  }
  if (extension == ".obj") return size / 30;
  std::vector<std::string> t;
  std::size_t line_no = 0;
  unsigned long long n = 0;
  if (extension == ".off") {
    if (!next_line_tokens(in, t, line_no) || !parse_off_keyword(t[0])) return 0;
    std::vector<std::string> counts(t.begin() + 1, t.end());
    if (counts.empty() && !next_line_tokens(in, counts, line_no)) return 0;
    // A count the file cannot hold (6 bytes a face at least) is a truncation: the prescan says so.
    return counts.size() >= 2 && parse_count(counts[1], n) && n <= size / 6 ? n : 0;
  }
  // PLY: the face element's count; the header ends within a few kilobytes.
  std::string line;
  for (int lines = 0; lines < 1000 && std::getline(in, line) && line.rfind("end_header", 0) != 0; ++lines) {
    std::istringstream ls(line);
    std::string kw, name, count;
    if (ls >> kw >> name >> count && kw == "element" && name == "face" && parse_count(count, n)) return n <= size / 7 ? n : 0;
  }
  return 0;
}

}  // namespace topomap::mesh::internal
