#pragma once
// A small command-line parser for topomap's subcommands: flags, options with values and
// positional arguments, with generated --help text. Usage errors throw UsageError (exit code 2).
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace topomap::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;         // "--json"
  std::string value_name;   // empty for a flag, else e.g. "DIR"
  std::string help;
};

struct CommandSpec {
  std::string name;                     // "info"
  std::string summary;                  // one line
  std::vector<std::string> positionals; // e.g. {"MESH"}
  std::vector<OptionSpec> options;
  std::size_t optional_positionals = 0;  // how many of the last positionals may be left out

  std::string usage() const;  // the full --help text
};

class Arguments {
 public:
  // Parses argv after the subcommand name. --help is recognized and reported by help().
  Arguments(const CommandSpec& spec, const std::vector<std::string>& args);

  bool help() const { return help_; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  const std::string& positional(std::size_t i) const { return positionals_.at(i); }
  std::size_t positionals() const { return positionals_.size(); }

 private:
  bool help_ = false;
  std::map<std::string, bool> flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

}  // namespace topomap::cli
