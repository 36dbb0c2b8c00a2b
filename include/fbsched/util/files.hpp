#pragma once
// Small text helpers shared by the readers and writers.
#include <string>

namespace fbsched::util {

// Writes text to path whole or not at all: a temporary file beside it, then a rename (outputs are never
// half-written, e.g. by a killed run). Throws Error naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

// s without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim(const std::string& s);

}  // namespace fbsched::util
