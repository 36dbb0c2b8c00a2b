#include "fbsched/util/csv.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"

namespace fbsched::util {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

int CsvTable::find_column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvTable::column(const std::string& name) const {
  const int c = find_column(name);
  if (c < 0) throw Error(fmt::format("{}: missing column '{}' in the header", path, name));
  return c;
}

void CsvTable::fail_row(std::size_t r, const std::string& message) const {
  throw Error(fmt::format("{}:{}: {}", path, row_lines.at(r), message));
}

double CsvTable::number(std::size_t r, int c) const {
  const std::string& s = rows.at(r).at(c);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    fail_row(r, fmt::format("column '{}': '{}' is not a number", header.at(c), s));
  return v;
}

CsvTable parse_csv(const std::string& text, const std::string& name) {
  CsvTable t;
  t.path = name;
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    auto cells = split(s);
    if (t.header.empty()) {
      t.header = std::move(cells);
      continue;
    }
    if (cells.size() != t.header.size()) {
      throw Error(
          fmt::format("{}:{}: expected {} cells, got {}", name, line_no, t.header.size(), cells.size()));
    }
    t.rows.push_back(std::move(cells));
    t.row_lines.push_back(line_no);
  }
  if (t.header.empty()) throw Error(fmt::format("{}: empty CSV file (no header)", name));
  return t;
}

CsvTable read_csv(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("CSV file '{}' not found", path));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), path);
}

}  // namespace fbsched::util
