#pragma once
// Output files of the training commands, written whole or not at all (a temporary file renamed).
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "fbsched/util/files.hpp"

namespace fbsched::app {

using util::write_file_atomically;

// theta as a configuration fragment: `fbsched --config FILE simulate ...` uses it.
inline std::string theta_fragment(const std::vector<std::string>& comments,
                                  const std::vector<double>& theta) {
  std::string s;
  for (const std::string& c : comments) s += "# " + c + "\n";
  s += "scheduler:\n  theta: [";
  for (std::size_t k = 0; k < theta.size(); ++k) s += fmt::format("{}{:.6g}", k ? ", " : "", theta[k]);
  s += "]\n";
  return s;
}

// FILE.yaml -> FILE<suffix> (e.g. "_history.csv").
inline std::string sibling_path(const std::string& path, const std::string& suffix) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

inline std::string theta_text(const std::vector<double>& theta) {
  std::string s = "(";
  for (std::size_t k = 0; k < theta.size(); ++k) s += fmt::format("{}{:.3g}", k ? ", " : "", theta[k]);
  return s + ")";
}

}  // namespace fbsched::app
