#pragma once
// Text helpers shared by the report pages.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fbsched::report {

inline std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

// A number from JSON for a table cell (an en dash for null).
inline std::string fmt_num(const nlohmann::json& v, const char* f = "{:.3f}") {
  if (v.is_null()) return "&ndash;";
  if (v.is_number_integer()) return std::to_string(v.get<long>());
  return fmt::format(fmt::runtime(f), v.get<double>());
}

// The one page template of the survey, compare and ensemble pages (issue 24: each wrote its own head): a
// self-contained HTML page (no external resource) with the reports' shared stylesheet. body is the markup
// after <body>, starting with its <h1>; wide pages (many columns) ask for a wider column and unwrapped cells.
struct PageLayout {
  std::string title;  // the <title>
  int max_width_px = 1000;
  bool nowrap_cells = false;
};
std::string page_html(const PageLayout& layout, const std::string& body);

// A report page's directory: created on construction, every file written into it recorded, the figures'
// markup (an image with its caption under it) gathered, and index.html written last. Files are written into
// a hidden staging directory inside it and moved into place only once index.html is written (issue 23: a
// full disk left a truncated figure and no index); a page that fails leaves the directory as it was.
class PageFiles {
 public:
  explicit PageFiles(std::string dir);
  ~PageFiles();
  PageFiles(const PageFiles&) = delete;
  PageFiles& operator=(const PageFiles&) = delete;
  // The path of a new file in the directory (recorded).
  std::string path(const std::string& name);
  void figure(const std::string& file, const std::string& caption);
  void heading(const std::string& text) { figures_ += "<h2>" + html_escape(text) + "</h2>\n"; }
  void raw(const std::string& html) { figures_ += html; }
  const std::string& figures() const { return figures_; }
  const std::string& dir() const { return dir_; }
  // Writes index.html and returns every file written.
  std::vector<std::string> write_index(const std::string& html);

 private:
  std::string dir_, staging_, figures_;
  std::vector<std::string> files_;
  bool created_dir_ = false, done_ = false;
};

}  // namespace fbsched::report
