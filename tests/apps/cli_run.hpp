#pragma once
// Runs the fbsched tool for end-to-end tests: exit status and combined stdout + stderr.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "common/scratch.hpp"

namespace fbsched::test {

struct CliRun {
  int status;
  std::string out;
};

inline CliRun run(const std::string& args) {
  const std::string cmd = std::string(FBSCHED_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// Writes text to a file under the test's temporary directory and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = fbsched::test::scratch(name);
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

}  // namespace fbsched::test
