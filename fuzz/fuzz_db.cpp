// The database readers: any file handed to metrics, report, explain or --resume.
#include <string>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;
  const std::string path = fbsched::fuzz::write_input(data, size, ".db");
  fbsched::fuzz::expect_only_errors([&] { (void)fbsched::io::read_visit_table(path); });
  fbsched::fuzz::expect_only_errors([&] { (void)fbsched::io::read_visit_table(path, {true}); });
  fbsched::fuzz::expect_only_errors([&] {
    const fbsched::io::OpsimDb db = fbsched::io::OpsimDb::open(path, false);
    (void)db.read_info();
    (void)db.visits();
    (void)db.nights();
    (void)db.explanations();
    (void)db.last_night();
  });
  return 0;
}
