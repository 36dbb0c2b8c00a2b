#pragma once
// Text helpers shared by the report pages.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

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

}  // namespace fbsched::report
