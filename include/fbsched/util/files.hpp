#pragma once
// Small text helpers shared by the readers and writers.
#include <string>
#include <string_view>

namespace fbsched::util {

// Writes text to path whole or not at all: a temporary file beside it, then a rename (outputs are never
// half-written, e.g. by a killed run). Throws Error naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

// An output can be written: not a directory, in a directory that exists (checked before a long run, so that
// it does not fail at its end after writing other outputs).
void check_output_path(const std::string& path);

// The 64-bit FNV-1a hash of s as 16 hex digits (a configuration's fingerprint in status and summaries).
std::string fnv1a_hex(std::string_view s);

// s without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim(const std::string& s);

}  // namespace fbsched::util
