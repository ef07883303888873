#include "view/view_data.h"

#include "mesh/triangle_indices.h"

#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace topomap::view {
namespace fs = std::filesystem;

void Blob::add(const std::string& name, const char* type, const void* data, std::size_t count, std::size_t size) {
  while (data_.size() % 4 != 0) data_.push_back('\0');
  arrays_.push_back({{"name", name}, {"type", type}, {"offset", data_.size()}, {"count", count}});
  data_.append(static_cast<const char*>(data), count * size);
}

std::string Blob::finish(const nlohmann::json& meta) const {
  std::string header = nlohmann::json{{"meta", meta}, {"arrays", arrays_}}.dump();
  while (header.size() % 4 != 0) header.push_back(' ');
  std::string out = "TMV1";
  const std::uint32_t n = static_cast<std::uint32_t>(header.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  out += header;
  out += data_;
  return out;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

// Whitespace-separated numbers from a text, without copying it.
class Numbers {
 public:
  Numbers(const std::string& text, std::size_t at, const fs::path& file) : p_(text.data() + at), end_(text.data() + text.size()), file_(file) {}
  template <class T>
  T next(const char* what) {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
    T value{};
    const auto r = std::from_chars(p_, end_, value);
    if (r.ec != std::errc()) throw std::runtime_error(file_.string() + ": " + what + " cannot be read");
    p_ = r.ptr;
    return value;
  }

 private:
  const char* p_;
  const char* end_;
  const fs::path& file_;
};

}  // namespace

std::string metamesh_blob(const fs::path& dir) {
  const fs::path file = dir / "metamesh.ply";
  const std::string text = read_bytes(file);
  const std::size_t end = text.find("end_header\n");
  if (text.rfind("ply\n", 0) != 0 || end == std::string::npos) throw std::runtime_error(file.string() + ": not an ASCII PLY");
  std::istringstream header(text.substr(0, end));
  std::size_t vertices = 0, faces = 0;
  std::string props;
  for (std::string line; std::getline(header, line);) {
    std::istringstream s(line);
    std::string w, a, b;
    s >> w >> a >> b;
    if (w == "format" && a != "ascii") throw std::runtime_error(file.string() + ": not an ASCII PLY");
    if (w == "element" && a == "vertex") vertices = std::stoul(b);
    if (w == "element" && a == "face") faces = std::stoul(b);
    if (w == "property" && a != "list") props += b + " ";
  }
  if (props != "x y z x2 y2 z2 red green blue ") throw std::runtime_error(file.string() + ": vertex properties are not x y z x2 y2 z2 red green blue");
  Numbers in(text, end + 11, file);
  std::vector<float> source(3 * vertices), target(3 * vertices);
  std::vector<std::uint8_t> color(3 * vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    for (int i = 0; i < 3; ++i) source[3 * v + i] = static_cast<float>(in.next<double>("a vertex"));
    for (int i = 0; i < 3; ++i) target[3 * v + i] = static_cast<float>(in.next<double>("a vertex"));
    for (int i = 0; i < 3; ++i) color[3 * v + i] = static_cast<std::uint8_t>(in.next<unsigned>("a colour"));
  }
  std::vector<std::uint32_t> tri(3 * faces);
  for (std::size_t f = 0; f < faces; ++f) {
    if (in.next<unsigned>("a face") != 3) throw std::runtime_error(file.string() + ": face " + std::to_string(f) + " is not a triangle");
    for (int i = 0; i < 3; ++i) {
      tri[3 * f + i] = in.next<std::uint32_t>("a face");
      if (tri[3 * f + i] >= vertices) throw std::runtime_error(file.string() + ": face " + std::to_string(f) + " names a vertex out of range");
    }
  }
  Blob blob;
  blob.add("source", source);
  blob.add("target", target);
  blob.add("color", color);
  blob.add("faces", tri);
  const fs::path domain = dir / "metamesh_domain.bin";
  bool has_domain = false;
  if (fs::exists(domain)) {
    const std::string bytes = read_bytes(domain);
    if (bytes.size() != 2 * vertices * sizeof(float)) throw std::runtime_error(domain.string() + ": not 2 floats per meta-vertex");
    std::vector<float> uv(2 * vertices);
    std::memcpy(uv.data(), bytes.data(), bytes.size());
    blob.add("domain", uv);
    has_domain = true;
  }
  return blob.finish({{"vertices", vertices}, {"faces", faces}, {"domain", has_domain}});
}

std::string input_blob(const mesh::LoadedMesh& m) {
  std::vector<float> positions;
  positions.reserve(3 * m.mesh.number_of_vertices());
  for (auto v : m.mesh.vertices())
    for (int i = 0; i < 3; ++i) positions.push_back(static_cast<float>(m.mesh.point(v)[i]));
  std::vector<std::uint32_t> faces;
  for (const auto& t : mesh::triangle_indices(m.mesh)) faces.insert(faces.end(), t.begin(), t.end());
  std::vector<std::uint32_t> numbers;
  for (std::size_t v = 0; v < m.mesh.number_of_vertices(); ++v) numbers.push_back(static_cast<std::uint32_t>(m.input_vertex.empty() ? v : m.input_vertex[v]));
  Blob blob;
  blob.add("positions", positions);
  blob.add("faces", faces);
  blob.add("file_vertex", numbers);
  return blob.finish({{"vertices", m.mesh.number_of_vertices()}, {"faces", m.mesh.number_of_faces()}});
}

}  // namespace topomap::view
