#pragma once
// The binary arrays `topomap view` sends to its page: a map's meta-mesh and the input meshes.
//
// Format ("TMV1"): 4 bytes magic "TMV1", a little-endian uint32 L, L bytes of JSON (padded with
// spaces to a multiple of 4) {"meta": {...}, "arrays": [{"name", "type", "offset", "count"}]},
// then the arrays, each at a multiple of 4 bytes from the start of the data that follows the
// header. Types: "f32", "u32", "u8". The page reads them as typed-array views, no parsing.
#include "mesh/load_mesh.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace topomap::view {

class Blob {
 public:
  void add(const std::string& name, const std::vector<float>& a) { add(name, "f32", a.data(), a.size(), sizeof(float)); }
  void add(const std::string& name, const std::vector<std::uint32_t>& a) { add(name, "u32", a.data(), a.size(), 4); }
  void add(const std::string& name, const std::vector<std::uint8_t>& a) { add(name, "u8", a.data(), a.size(), 1); }
  std::string finish(const nlohmann::json& meta) const;

 private:
  void add(const std::string& name, const char* type, const void* data, std::size_t count, std::size_t size);
  nlohmann::json arrays_ = nlohmann::json::array();
  std::string data_;
};

// The bytes of a file; throws std::runtime_error naming it when it cannot be read.
std::string read_bytes(const std::filesystem::path& file);

// metamesh.ply of `dir` (the ASCII PLY `topomap map` writes: x y z x2 y2 z2 red green blue, then
// triangles) as arrays "source" and "target" (f32, 3 per vertex), "color" (u8, 3 per vertex),
// "faces" (u32, 3 per face), and "domain" (f32, 2 per vertex) when metamesh_domain.bin is there.
// Throws std::runtime_error naming the file and the problem.
std::string metamesh_blob(const std::filesystem::path& dir);

// An input mesh: "positions" (f32), "faces" (u32, 3 per face), "file_vertex" (u32: each vertex's
// number in the file, as feature files count them).
std::string input_blob(const mesh::LoadedMesh& m);

}  // namespace topomap::view
