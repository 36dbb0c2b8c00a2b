#pragma once
// A small CSV reader: a header row naming the columns, then data rows. Errors name the file and line.
#include <string>
#include <vector>

namespace fbsched::util {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;  // file line of each row (1-based)

  // Index of a column; throws Error naming the file and the column when absent.
  int column(const std::string& name) const;
  // Index of a column, or -1.
  int find_column(const std::string& name) const;
  // The number in row r, column c; throws Error naming file, line and column when not a number.
  double number(std::size_t r, int c) const;
  [[noreturn]] void fail_row(std::size_t r, const std::string& message) const;
};

// Reads a CSV file (comma separated, '#' comment lines and blank lines skipped, cells trimmed).
// Throws Error for a missing file, an empty file, or a row with the wrong number of cells.
CsvTable read_csv(const std::string& path);
CsvTable parse_csv(const std::string& text, const std::string& name);

}  // namespace fbsched::util
