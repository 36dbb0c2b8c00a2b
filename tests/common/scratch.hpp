#pragma once
// A fresh temporary directory for each test (issue 13): created on first use under the test temp
// directory with a unique name, removed when the test ends, so runs in parallel, repeated runs and a
// user's own files never collide.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace fbsched::test {

class ScratchDirs : public ::testing::EmptyTestEventListener {
 public:
  static ScratchDirs& instance() {
    static ScratchDirs* dirs = [] {
      auto* d = new ScratchDirs;
      ::testing::UnitTest::GetInstance()->listeners().Append(d);  // gtest owns it from here
      return d;
    }();
    return *dirs;
  }
  const std::string& dir() {
    if (dir_.empty()) {
      std::string pattern = std::string(::testing::TempDir()) + "fbsched_test_XXXXXX";
      if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
      dir_ = pattern;
    }
    return dir_;
  }
  void OnTestEnd(const ::testing::TestInfo&) override {
    if (dir_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    dir_.clear();
  }

 private:
  std::string dir_;
};

// The current test's own directory.
inline std::string scratch_dir() {
  return ScratchDirs::instance().dir();
}
// A path in it.
inline std::string scratch(const std::string& name) {
  return scratch_dir() + "/" + name;
}

}  // namespace fbsched::test
