#include "fbsched/util/files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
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

void check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (path.empty()) throw Error("an output path is empty");
  if (fs::is_directory(p)) throw Error(fmt::format("{} is a directory, not a file to write", path));
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir)) throw Error(fmt::format("output directory {} does not exist", dir.string()));
}

void write_file_atomically(const std::string& path, const std::string& text) {
  check_output_path(path);
  const std::filesystem::path p(path);
  // Hidden, beside the output (the rename is then atomic), and removed on any failure: a full disk or a
  // write error leaves nothing behind (issue 23).
  const std::string tmp = (p.parent_path() / fmt::format(".{}.tmp", p.filename().string())).string();
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(fmt::format("cannot write {}: {}", path, why));
  };
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    if (!out) fail(std::strerror(errno));
    out << text;
    out.flush();
    if (!out) fail(errno ? std::strerror(errno) : "write failed");
    out.close();
    if (out.fail()) fail(errno ? std::strerror(errno) : "close failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace fbsched::util
