// The one page template of the survey, compare and ensemble pages (issue 24).
#include <gtest/gtest.h>

#include "fbsched/report/html.hpp"

namespace fbsched::report {
namespace {

TEST(PageTemplate, OneSelfContainedPageWithTheSharedStylesheet) {
  const std::string html = page_html({"a <b> & c"}, "<h1>T</h1>\n<p>x</p>\n");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">", 0), 0u);
  EXPECT_NE(html.find("<title>a &lt;b&gt; &amp; c</title>"), std::string::npos);  // escaped
  EXPECT_NE(html.find("max-width: 1000px"), std::string::npos);
  EXPECT_NE(html.find("<body>\n<h1>T</h1>\n<p>x</p>\n</body></html>\n"), std::string::npos);
  EXPECT_EQ(html.find("nowrap"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing fetched from elsewhere
  // Every class the three pages use is styled by the one sheet.
  for (const char* cls : {".flags", ".ok", "td.diff", "td.sig", ".row", ".caption"})
    EXPECT_NE(html.find(cls), std::string::npos) << cls;
}

TEST(PageTemplate, AWidePageWidensAndKeepsCellsOnOneLine) {
  const std::string html = page_html({"wide", 1100, true}, "<h1>W</h1>\n");
  EXPECT_NE(html.find("max-width: 1100px"), std::string::npos);
  EXPECT_NE(html.find("td, th { white-space: nowrap; }"), std::string::npos);
}

}  // namespace
}  // namespace fbsched::report
