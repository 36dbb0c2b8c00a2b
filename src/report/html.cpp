#include "fbsched/report/html.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "fbsched/util/error.hpp"

namespace fbsched::report {

std::string page_html(const PageLayout& layout, const std::string& body) {
  return fmt::format(
      R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{}</title>
<style>
body {{ font-family: sans-serif; margin: 2em auto; max-width: {}px; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; }} td, th {{ border: 1px solid #bbb; padding: 4px 8px; text-align: right; }}
{}th {{ background: #eee; }} td.diff {{ background: #fdeed9; }} td.sig {{ background: #fde0c5; font-weight: bold; }} td.sigu {{ background: #fdf3e7; }}
.flags {{ background: #fdeed9; border: 1px solid #e0a060; padding: 0.5em 1em; }}
.ok {{ background: #e3f3ec; padding: 0.5em 1em; }} figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; }}
figcaption, .caption {{ color: #555; font-size: 90%; }} .row {{ display: flex; gap: 1%; }}
</style></head><body>
{}</body></html>
)",
      html_escape(layout.title), layout.max_width_px,
      layout.nowrap_cells ? "td, th { white-space: nowrap; } " : "", body);
}

PageFiles::PageFiles(std::string dir) : dir_(std::move(dir)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw Error(fmt::format("--out {} exists and is not a directory", dir_));
  created_dir_ = !fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", dir_, ec.message()));
  staging_ = (fs::path(dir_) / ".fbsched-report.partial").string();
  fs::remove_all(staging_, ec);  // a killed run's
  fs::create_directory(staging_, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", staging_, ec.message()));
}

PageFiles::~PageFiles() {
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
  if (!done_ && created_dir_) std::filesystem::remove(dir_, ec);  // only if empty
}

std::string PageFiles::path(const std::string& name) {
  files_.push_back(name);
  return (std::filesystem::path(staging_) / name).string();
}

void PageFiles::figure(const std::string& file, const std::string& caption) {
  if (file.size() > 4 &&
      file.compare(file.size() - 4, 4, ".pdf") == 0) {  // browsers do not show a PDF as an image
    figures_ += fmt::format("<figure><a href=\"{}\">{} (PDF)</a><figcaption>{}</figcaption></figure>\n", file,
                            file, html_escape(caption));
    return;
  }
  figures_ += fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n", file,
                          html_escape(caption), html_escape(caption));
}

std::vector<std::string> PageFiles::write_index(const std::string& html) {
  {
    std::ofstream f(path("index.html"));
    f << html;
    f.close();
    if (!f) throw Error(fmt::format("cannot write {}/index.html", dir_));
  }
  // Everything written: into place, each file by a rename (no copy, so no space is needed).
  std::vector<std::string> names = files_;
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  for (const std::string& name : names) {
    std::error_code ec;
    std::filesystem::rename(std::filesystem::path(staging_) / name, std::filesystem::path(dir_) / name, ec);
    if (ec) throw Error(fmt::format("cannot move {} into {}: {}", name, dir_, ec.message()));
  }
  done_ = true;
  return files_;
}

}  // namespace fbsched::report
