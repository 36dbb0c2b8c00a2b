#include "fbsched/util/files.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "fbsched/util/error.hpp"

namespace fbsched::util {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw Error(fmt::format("cannot write {}", path));
    out << text;
    if (!out) throw Error(fmt::format("cannot write {}", path));
  }
  std::filesystem::rename(tmp, path);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace fbsched::util
