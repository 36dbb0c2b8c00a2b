// Two surveys side by side (issue 17): a survey compared with itself differs by nothing anywhere, one with
// another seed does; and the report opens in a real browser (headless Chromium) with every image loaded, no
// console error and a screenshot that is not blank.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "../apps/cli_run.hpp"
#include "common/files.hpp"
#include "common/scratch.hpp"

namespace {

using fbsched::test::run;

using fbsched::test::slurp;

// Every numeric leaf of a difference document, with its path.
void leaves(const nlohmann::json& j, const std::string& path,
            const std::function<void(const std::string&, double)>& f) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) leaves(it.value(), path + "." + it.key(), f);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) leaves(j[i], path + "[" + std::to_string(i) + "]", f);
  } else if (j.is_number()) {
    f(path, j.get<double>());
  }
}

struct Surveys {
  std::string dir, a, b;
};

// Two short surveys in the calling test's own scratch directory, made for each test: the directory goes when
// the test ends, so surveys kept for the whole process would be gone for the next test run in it.
Surveys surveys() {
  Surveys x;
  x.dir = fbsched::test::scratch("compare");
  std::filesystem::create_directories(x.dir);
  x.a = x.dir + "/a.db";
  x.b = x.dir + "/b.db";
  EXPECT_EQ(run("simulate --nights 2 --quiet --out " + x.a).status, 0);
  EXPECT_EQ(run("simulate --nights 2 --quiet --seed 5 --out " + x.b).status, 0);
  return x;
}

}  // namespace

TEST(CompareReport, ASurveyComparedWithItselfShowsZeroEverywhere) {
  const Surveys s = surveys();
  const std::string out = s.dir + "/self";
  const auto r = run("report " + s.a + " --compare " + s.a + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json c = nlohmann::json::parse(slurp(out + "/compare.json"));
  int n = 0;
  leaves(c["difference"], "", [&](const std::string& path, double v) {
    ++n;
    EXPECT_EQ(v, 0.0) << path;
  });
  EXPECT_GT(n, 100);
  const std::string html = slurp(out + "/index.html");
  EXPECT_EQ(html.find("class=\"diff\""), std::string::npos);
  for (const char* png : {"coadd_diff_r.png", "altaz_all_A.png", "altaz_all_B.png"}) {
    cairo_surface_t* img = cairo_image_surface_create_from_png((out + "/" + png).c_str());
    EXPECT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS) << png;
    cairo_surface_destroy(img);
  }
}

TEST(CompareReport, AnotherSeedDiffers) {
  const Surveys s = surveys();
  const std::string out = s.dir + "/other";
  ASSERT_EQ(run("report " + s.a + " --compare " + s.b + " --out " + out).status, 0);
  const nlohmann::json c = nlohmann::json::parse(slurp(out + "/compare.json"));
  EXPECT_NE(c["difference"]["visits"].get<double>(), 0.0);
  EXPECT_NE(slurp(out + "/index.html").find("class=\"diff\""), std::string::npos);
}

TEST(Report, SameScaleGivesEveryBandsDepthMapOneColourScale) {
  const Surveys s = surveys();
  auto scales = [&](const std::string& flag) {
    const std::string out = s.dir + "/scale" + flag;
    EXPECT_EQ(run("report " + s.a + " --out " + out + " " + flag).status, 0);
    const std::string html = slurp(out + "/index.html");
    std::set<std::string> found;
    const std::regex re("Colour scale ([0-9.]+-[0-9.]+) mag");
    for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it)
      found.insert((*it)[1].str());
    return found;
  };
  EXPECT_EQ(scales("--same-scale").size(), 1u);
  EXPECT_GT(scales("").size(), 1u);
}

TEST(Report, VectorFiguresAreOneOptionAway) {
  const Surveys s = surveys();
  for (const std::string fmt : {"svg", "pdf"}) {
    const std::string out = s.dir + "/vector_" + fmt;
    ASSERT_EQ(run("report " + s.a + " --out " + out + " --format " + fmt).status, 0);
    const std::string html = slurp(out + "/index.html");
    EXPECT_NE(html.find("coadd_r." + fmt), std::string::npos);
    EXPECT_EQ(html.find(".png"), std::string::npos) << fmt;
    for (const std::string name : {"coadd_r", "altaz_all", "visits_per_night", "revisit_gaps"}) {
      const std::string head = slurp(out + "/" + name + "." + fmt).substr(0, 200);
      if (fmt == "svg")
        EXPECT_NE(head.find("<svg"), std::string::npos) << name;
      else
        EXPECT_EQ(head.rfind("%PDF-", 0), 0u) << name;
    }
  }
}

TEST(ReportInBrowser, LoadsEveryImageWithNoConsoleErrorAndIsNotBlank) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium not found (scripts/setup.sh installs it)";
  const Surveys s = surveys();
  const std::string out = s.dir + "/browser";
  ASSERT_EQ(run("report " + s.a + " --out " + out).status, 0);
  // A copy of the page that, once loaded, writes into its title how many images it has and how many broke.
  std::string html = slurp(out + "/index.html");
  const auto body_end = html.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  html.insert(body_end,
              "<script>window.addEventListener('load', () => { const imgs = [...document.images]; "
              "const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length; "
              "document.title = 'images ' + imgs.length + ' broken ' + broken; });</script>");
  std::ofstream(out + "/check.html") << html;
  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
      "--enable-logging=stderr --v=0 --virtual-time-budget=3000 ";
  const std::string dom = out + "/dom.html", log = out + "/console.log";
  ASSERT_EQ(
      std::system((chromium + "--dump-dom file://" + out + "/check.html > " + dom + " 2> " + log).c_str()), 0)
      << slurp(log);
  const std::string d = slurp(dom);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(d, m, std::regex("<title>images (\\d+) broken (\\d+)</title>")))
      << d.substr(0, 400);
  EXPECT_GE(std::stoi(m[1]), 15);  // maps, histograms, cadence, the alt/az panels, conditions
  EXPECT_EQ(m[2], "0");
  const std::string console = slurp(log);
  for (const char* bad : {"Uncaught", "ERR_FILE_NOT_FOUND", "Failed to load", "SyntaxError"})
    EXPECT_EQ(console.find(bad), std::string::npos) << bad << "\n" << console;
  // The page as a reader sees it: a screenshot with real content, not one colour.
  const std::string shot = out + "/shot.png";
  ASSERT_EQ(std::system((chromium + "--window-size=1100,1800 --screenshot=" + shot + " file://" + out +
                         "/index.html > /dev/null 2>&1")
                            .c_str()),
            0);
  cairo_surface_t* img = cairo_image_surface_create_from_png(shot.c_str());
  ASSERT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
  const int stride = cairo_image_surface_get_stride(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  long non_white = 0, coloured = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = px + y * stride + 4 * x;
      non_white += p[0] < 240 || p[1] < 240 || p[2] < 240;
      coloured += std::abs(p[0] - p[1]) > 40 || std::abs(p[1] - p[2]) > 40;  // the figures' colours
    }
  cairo_surface_destroy(img);
  EXPECT_GT(static_cast<double>(non_white) / (static_cast<double>(w) * h), 0.03);
  EXPECT_GT(coloured, 1000);
}
