#include "fbsched/report/html.hpp"

#include <filesystem>
#include <fstream>

#include "fbsched/util/error.hpp"

namespace fbsched::report {

PageFiles::PageFiles(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", dir_, ec.message()));
}

std::string PageFiles::path(const std::string& name) {
  files_.push_back(name);
  return (std::filesystem::path(dir_) / name).string();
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
  std::ofstream f(path("index.html"));
  f << html;
  f.close();
  if (!f) throw Error(fmt::format("cannot write {}/index.html", dir_));
  return files_;
}

}  // namespace fbsched::report
