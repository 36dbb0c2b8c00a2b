#include "fbsched/util/files.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "fbsched/util/error.hpp"

namespace fbsched::util {

std::string fnv1a_hex(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis and prime (64-bit)
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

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
