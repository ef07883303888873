#pragma once
// SHA-256 of a file's bytes (FIPS 180-4), for recording which input an output was made from.
#include <filesystem>
#include <string>

namespace topomap::cli {

// Lowercase hex digest, or an empty string if the file cannot be read.
std::string sha256_file(const std::filesystem::path& file);
std::string sha256(const std::string& bytes);

}  // namespace topomap::cli
