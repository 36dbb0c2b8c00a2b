#pragma once
// A file's whole text, for tests (one helper instead of one per test file).
#include <fstream>
#include <sstream>
#include <string>

namespace fbsched::test {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace fbsched::test
