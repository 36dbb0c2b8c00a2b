#pragma once
// Checked reads of one SQLite result row (issue 13: every database read checks types, NULLs and ranges,
// and names the table, row and column of the first bad value). A database may come from anywhere (another
// scheduler, a hand edit, a damaged disk), so nothing read becomes state unchecked.
#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "fbsched/sim/record_rules.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {

// A bad value in a database row; a reader may skip the row and count it instead of stopping.
class BadRow : public Error {
 public:
  using Error::Error;
};

class RowReader {
 public:
  RowReader(sqlite3_stmt* stmt, std::string path, std::string table)
      : s_(stmt), path_(std::move(path)), table_(std::move(table)) {}
  // The row's identity for messages (its rowid or primary key).
  void at_row(std::int64_t id) { row_ = id; }

  // A finite number in [lo, hi]; NULL gives NaN when nullable, else an error.
  double real(int col, const char* name, double lo, double hi, bool nullable = false) const;
  // The same with the column's rule from the shared table (visit_rules.hpp).
  double real(int col, const sim::ColumnRule& r, bool nullable = false) const {
    return real(col, r.name.data(), r.lo, r.hi, nullable);
  }
  // An integer in [lo, hi] (a REAL holding an integral value is accepted).
  std::int64_t integer(int col, const char* name, std::int64_t lo, std::int64_t hi) const;
  int integer32(int col, const char* name, int lo, int hi) const {
    return static_cast<int>(integer(col, name, lo, hi));
  }
  // Text (NULL reads as "" when nullable); valid UTF-8 is not required, but NUL bytes are refused.
  std::string text(int col, const char* name, bool nullable = true) const;

  [[noreturn]] void fail(const char* name, const std::string& problem) const;

 private:
  sqlite3_stmt* s_;
  std::string path_, table_;
  std::int64_t row_ = 0;
};

}  // namespace fbsched::io
