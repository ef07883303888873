#include "cli/arguments.h"

#include <algorithm>
#include <sstream>

namespace topomap::cli {

std::string CommandSpec::usage() const {
  std::ostringstream out;
  out << "usage: topomap " << name;
  for (std::size_t i = 0; i < positionals.size(); ++i)
    out << ' ' << (i + optional_positionals >= positionals.size() ? "[" + positionals[i] + "]" : positionals[i]);
  if (!options.empty()) out << " [options]";
  out << "\n\n" << summary << "\n\noptions:\n";
  auto line = [&](const std::string& left, const std::string& help) {
    out << "  " << left << std::string(left.size() < 24 ? 24 - left.size() : 1, ' ') << help << '\n';
  };
  for (const auto& o : options) line(o.name + (o.value_name.empty() ? "" : " " + o.value_name), o.help);
  line("--help", "show this help and exit");
  return out.str();
}

Arguments::Arguments(const CommandSpec& spec, const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      return;
    }
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(a[1]) || a[1] == '.'))) {
      std::string key = a, inline_value;
      const bool has_inline = a.find('=') != std::string::npos;
      if (has_inline) {
        key = a.substr(0, a.find('='));
        inline_value = a.substr(a.find('=') + 1);
      }
      auto it = std::find_if(spec.options.begin(), spec.options.end(),
                             [&](const OptionSpec& o) { return o.name == key; });
      if (it == spec.options.end())
        throw UsageError("unknown option '" + key + "' for 'topomap " + spec.name + "'");
      if (it->value_name.empty()) {
        if (has_inline) throw UsageError("option '" + key + "' takes no value");
        flags_[key] = true;
      } else if (has_inline) {
        values_[key] = inline_value;
      } else {
        if (i + 1 >= args.size()) throw UsageError("option '" + key + "' needs a value " + it->value_name);
        values_[key] = args[++i];
      }
      continue;
    }
    positionals_.push_back(a);
  }
  const std::size_t most = spec.positionals.size(), least = most - std::min(most, spec.optional_positionals);
  if (positionals_.size() < least || positionals_.size() > most) {
    std::string want;
    for (const auto& p : spec.positionals) want += (want.empty() ? "" : " ") + p;
    throw UsageError("'topomap " + spec.name + "' expects " +
                     (want.empty() ? std::string("no arguments") : want) + ", got " +
                     std::to_string(positionals_.size()) + " argument(s)");
  }
}

std::optional<std::string> Arguments::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

}  // namespace topomap::cli
