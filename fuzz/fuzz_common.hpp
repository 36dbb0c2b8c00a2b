#pragma once
// Shared by the fuzz targets: run one input, accept fbsched::Error (the promised reaction to bad input),
// let anything else escape so that libFuzzer reports it.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "fbsched/util/error.hpp"

namespace fbsched::fuzz {

// A per-process scratch file holding the input, for readers that take a path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = "/tmp/fbsched_fuzz_" + std::to_string(::getpid()) + suffix;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return path;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

template <typename F>
int expect_only_errors(F&& f) {
  try {
    f();
  } catch (const fbsched::Error&) {
  }
  return 0;
}

}  // namespace fbsched::fuzz
