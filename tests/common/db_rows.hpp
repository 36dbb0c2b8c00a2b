#pragma once
// The rows of a query on a database, each as a '|'-joined line: for comparing tables in tests.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

namespace fbsched::test {

inline std::vector<std::string> rows(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  std::vector<std::string> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string line;
    for (int k = 0; k < sqlite3_column_count(s); ++k) {
      const unsigned char* t = sqlite3_column_text(s, k);
      if (k) line += '|';
      line.append(t ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out.push_back(line);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

}  // namespace fbsched::test
