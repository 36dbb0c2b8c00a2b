#pragma once
// One exception type for bad input: its message is a single line that names the problem, so the command-line
// tool can print it as is and exit non-zero.
#include <stdexcept>
#include <string>

namespace fbsched {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace fbsched
