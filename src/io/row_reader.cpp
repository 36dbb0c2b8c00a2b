#include "fbsched/io/row_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

namespace fbsched::io {
namespace {

// A short printable rendering of a bad value for the message.
std::string shown(sqlite3_stmt* s, int col) {
  switch (sqlite3_column_type(s, col)) {
    case SQLITE_NULL:
      return "NULL";
    case SQLITE_BLOB:
      return "a blob";
    default: {
      const unsigned char* p = sqlite3_column_text(s, col);
      std::string out;
      for (int i = 0; p && p[i] && i < 40; ++i)
        out += (p[i] >= 0x20 && p[i] < 0x7f) ? static_cast<char>(p[i]) : '?';
      return "'" + out + "'";
    }
  }
}

}  // namespace

void RowReader::fail(const char* name, const std::string& problem) const {
  throw BadRow(fmt::format("{}: table {}, row {}, column {}: {}", path_, table_, row_, name, problem));
}

double RowReader::real(int col, const char* name, double lo, double hi, bool nullable) const {
  const int type = sqlite3_column_type(s_, col);
  if (type == SQLITE_NULL) {
    if (nullable) return NAN;
    fail(name, "NULL where a number is needed");
  }
  if (type != SQLITE_INTEGER && type != SQLITE_FLOAT)
    fail(name, fmt::format("{} is not a number", shown(s_, col)));
  const double v = sqlite3_column_double(s_, col);
  if (!std::isfinite(v)) fail(name, fmt::format("{} is not finite", v));
  if (!(v >= lo && v <= hi)) fail(name, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

std::int64_t RowReader::integer(int col, const char* name, std::int64_t lo, std::int64_t hi) const {
  const int type = sqlite3_column_type(s_, col);
  if (type == SQLITE_NULL) fail(name, "NULL where an integer is needed");
  if (type == SQLITE_FLOAT) {
    const double v = sqlite3_column_double(s_, col);
    if (!(v == std::floor(v) && v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
      fail(name, fmt::format("{} is not an integer in [{}, {}]", v, lo, hi));
    return static_cast<std::int64_t>(v);
  }
  if (type != SQLITE_INTEGER) fail(name, fmt::format("{} is not an integer", shown(s_, col)));
  const std::int64_t v = sqlite3_column_int64(s_, col);
  if (v < lo || v > hi) fail(name, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

std::string RowReader::text(int col, const char* name, bool nullable) const {
  const int type = sqlite3_column_type(s_, col);
  if (type == SQLITE_NULL) {
    if (nullable) return "";
    fail(name, "NULL where text is needed");
  }
  const unsigned char* p = sqlite3_column_text(s_, col);
  const int n = sqlite3_column_bytes(s_, col);
  std::string out(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
  if (out.find('\0') != std::string::npos) fail(name, "text holds a NUL byte");
  return out;
}

}  // namespace fbsched::io
