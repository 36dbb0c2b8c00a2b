// The report of a short run: every PNG decodes at its expected size, and the HTML references only files that
// exist and no external resource.
#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "../apps/cli_run.hpp"
#include "common/scratch.hpp"

namespace {

using fbsched::test::run;

TEST(Report, FiguresDecodeAndTheHtmlIsSelfContained) {
  const std::string dir = fbsched::test::scratch("report_run");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string db = dir + "/run.db";
  ASSERT_EQ(run("simulate --nights 2 --quiet --out " + db).status, 0);
  const auto r = run("report " + db + " --out " + dir + "/report");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(dir + "/report/index.html");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("Table 6"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing fetched from elsewhere
  const std::regex src("src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it) {
    const std::string file = dir + "/report/" + (*it)[1].str();
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    if (file.size() > 3 && file.compare(file.size() - 3, 3, ".js") == 0) continue;  // the chart library
    cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
    ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << file;
    const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    const std::string name = (*it)[1].str();
    if (name.rfind("coadd_", 0) == 0 && name.find("hist") == std::string::npos) {
      EXPECT_EQ(w, 900);
      EXPECT_EQ(h, 540);
    } else if (name == "pair_fraction.png") {
      EXPECT_EQ(w, 900);
    } else if (name == "visits_per_night.png") {
      EXPECT_EQ(w, 900);
      EXPECT_EQ(h, 340);
    } else if (name.rfind("altaz_", 0) == 0) {
      EXPECT_EQ(w, 460) << name;  // polar plots
      EXPECT_EQ(h, 530) << name;
    } else {
      EXPECT_EQ(w, 640) << name;
    }
    cairo_surface_destroy(s);
    ++images;
  }
  EXPECT_EQ(images,
            6 + 5 + 1 + 1 + 1 + 7 +
                2);  // maps, region histograms, pairs, per night, gaps, alt/az, airmass + seeing
  EXPECT_EQ(run("report /nonexistent.db --out " + dir + "/x").status, 1);
}

}  // namespace
