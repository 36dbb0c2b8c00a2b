// The layers (issue 24; DESIGN.md, Layers; the README's architecture section): every #include of every
// library file, read as text, against the table of what each layer may include, and the build's layer
// libraries (CMakeLists.txt, fbsched_layer) against the same table. An include that runs up the table fails
// here, naming the file, the line and the layer it may not use; so does a layer library linking one it may
// not. Third-party libraries with a single home (SQLite and yaml-cpp in io, cpp-httplib in ops, cairo in
// report, MPI in util's session) are checked the same way.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// What each layer may include besides itself, bottom up.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> t = [] {
    std::map<std::string, std::set<std::string>> m;
    m["util"] = {};
    m["astro"] = {"util"};
    m["sky"] = {"astro", "util"};
    m["weather"] = {"astro", "util"};
    m["observatory"] = {"sky", "astro", "util"};
    m["scheduler"] = {"observatory", "sky", "weather", "astro", "util"};
    m["sim"] = {"scheduler", "observatory", "sky", "weather", "astro", "util"};
    m["metrics"] = {"sim", "sky", "astro", "util"};
    m["io"] = {"metrics", "sim", "scheduler", "observatory", "sky", "weather", "astro", "util"};
    const std::set<std::string> below_top = m["io"];
    for (const char* top : {"train", "ensemble", "ops", "report"}) {
      m[top] = below_top;
      m[top].insert("io");
    }
    // The whole-configuration check sits above every module it checks.
    m["setup"] = m["train"];
    m["setup"].insert("train");
    return m;
  }();
  return t;
}

// Third-party headers with one home layer.
const std::vector<std::pair<std::regex, std::string>>& homes() {
  static const std::vector<std::pair<std::regex, std::string>> h = {{std::regex(R"(^<sqlite3\.h>$)"), "io"},
                                                                    {std::regex(R"(^<yaml-cpp/)"), "io"},
                                                                    {std::regex(R"(^<httplib\.h>$)"), "ops"},
                                                                    {std::regex(R"(^<cairo)"), "report"},
                                                                    {std::regex(R"(^<mpi\.h>$)"), "util"}};
  return h;
}

std::string source_dir() {
  return FBSCHED_SOURCE_DIR;
}

struct Include {
  std::string file;
  int line;
  std::string target;  // "fbsched/<layer>/..." or "<...>"
};

// Every #include of the library's files: include/fbsched/<layer>/ and src/<layer>/.
std::map<std::string, std::vector<Include>> includes_by_layer() {
  std::map<std::string, std::vector<Include>> out;
  const std::regex inc(R"(^\s*#\s*include\s*([<"][^>"]+[>"]))");
  for (const std::string root : {"include/fbsched", "src"}) {
    for (const auto& e : fs::recursive_directory_iterator(source_dir() + "/" + root)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = fs::relative(e.path(), source_dir() + "/" + root).string();
      const std::string layer = rel.substr(0, rel.find('/'));
      if (rel.find('/') == std::string::npos) continue;
      std::ifstream in(e.path());
      std::string text;
      int n = 0;
      while (std::getline(in, text)) {
        ++n;
        std::smatch m;
        if (std::regex_search(text, m, inc)) {
          std::string t = m[1].str();
          if (t.front() == '"') t = t.substr(1, t.size() - 2);
          out[layer].push_back({fs::relative(e.path(), source_dir()).string(), n, t});
        }
      }
    }
  }
  return out;
}

// The layers a file may not use, as messages.
std::vector<std::string> upward_includes(const std::map<std::string, std::vector<Include>>& by_layer) {
  std::vector<std::string> bad;
  for (const auto& [layer, incs] : by_layer) {
    const auto it = allowed().find(layer);
    if (it == allowed().end()) {
      bad.push_back("folder " + layer + " is not a layer of the table");
      continue;
    }
    for (const Include& i : incs) {
      if (i.target.rfind("fbsched/", 0) == 0) {
        const std::string rest = i.target.substr(8);
        const std::string dep = rest.substr(0, rest.find('/'));
        if (dep != layer && !it->second.count(dep))
          bad.push_back(i.file + ":" + std::to_string(i.line) + ": layer " + layer + " may not include " +
                        i.target + " (layer " + dep + ")");
      } else if (i.target.front() == '<') {
        for (const auto& [re, home] : homes())
          if (std::regex_search(i.target, re) && layer != home)
            bad.push_back(i.file + ":" + std::to_string(i.line) + ": " + i.target + " belongs in layer " +
                          home + " only, not " + layer);
      }
    }
  }
  return bad;
}

TEST(Layers, NoIncludeRunsUpTheTable) {
  const auto by_layer = includes_by_layer();
  ASSERT_GE(by_layer.size(), 13u) << "the layers' folders were not found under " << source_dir();
  const std::vector<std::string> bad = upward_includes(by_layer);
  std::string all;
  for (const auto& b : bad) all += "\n  " + b;
  EXPECT_TRUE(bad.empty()) << bad.size() << " include(s) against the layer table:" << all;
}

// The check itself: an include of ops from sim, or SQLite from sim, is caught.
TEST(Layers, AnUpwardIncludeIsCaught) {
  std::map<std::string, std::vector<Include>> fake;
  fake["sim"] = {{"src/sim/x.cpp", 3, "fbsched/ops/service.hpp"},
                 {"src/sim/x.cpp", 4, "<sqlite3.h>"},
                 {"src/sim/x.cpp", 5, "fbsched/scheduler/scheduler.hpp"}};
  const auto bad = upward_includes(fake);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_NE(bad[0].find("layer sim may not include fbsched/ops/service.hpp"), std::string::npos) << bad[0];
  EXPECT_NE(bad[1].find("<sqlite3.h> belongs in layer io only"), std::string::npos) << bad[1];
}

// The build links each layer's library only with layers the table allows.
TEST(Layers, TheBuildsLayerLibrariesFollowTheTable) {
  std::ifstream in(source_dir() + "/CMakeLists.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::regex layer_call(R"(fbsched_layer\((\w+)([^)]*)\))");
  int seen = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), layer_call); it != std::sregex_iterator();
       ++it) {
    const std::string name = (*it)[1].str(), args = (*it)[2].str();
    if (name == "name") continue;  // the function's definition
    ++seen;
    ASSERT_TRUE(allowed().count(name)) << "layer library " << name << " is not in the table";
    std::istringstream words(args);
    std::string w;
    bool uses = false;
    while (words >> w) {
      if (w == "USES") {
        uses = true;
        continue;
      }
      if (w == "PUBLIC_LIBS" || w == "PRIVATE_LIBS" || w == "EXTRA_SOURCES") uses = false;
      if (uses) {
        EXPECT_TRUE(allowed().at(name).count(w)) << "layer " << name << " links layer " << w;
      }
    }
  }
  EXPECT_EQ(seen, static_cast<int>(allowed().size()));
}

}  // namespace
