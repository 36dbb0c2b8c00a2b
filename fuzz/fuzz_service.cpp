// The service's request bodies (issue 15): whatever a client sends to POST /v1/next or /v1/observed, the
// answer is a RequestError (a 4xx naming the field) or a valid answer; never a crash, a hang, a 500 or an
// exception of another kind. The first byte picks the endpoint, the rest is the body, parsed as the HTTP
// server parses it. One service on a scratch database serves the whole run, so reported visits accumulate
// and later inputs meet a state earlier ones changed, as a live service does.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "fbsched/io/config.hpp"
#include "fbsched/ops/request.hpp"
#include "fbsched/ops/service.hpp"

namespace {

fbsched::ops::Service& service() {
  static const std::string dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("fbsched_fuzz_service_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
  }();
  static const fbsched::io::Config config =
      fbsched::io::Config::from_text("sky_grid:\n  nside: 16\n", "fuzz.yaml");
  // Start in the survey's first night so that most times in the seed corpus fall in a night.
  static fbsched::ops::Service s(config, 1, dir + "/fuzz.db", NAN);
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 65536) return 0;  // the server refuses bodies over 64 KiB before parsing
  auto& s = service();
  try {
    const nlohmann::json body =
        fbsched::ops::parse_body(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    const auto answer = (data[0] & 1) ? s.observed(body) : s.next(body);
    (void)answer.dump();
  } catch (const fbsched::ops::RequestError& e) {
    if (e.status() < 400 || e.status() > 499) std::abort();
  }
  // Anything else (an fbsched::Error would be a 500; any other exception) escapes and libFuzzer reports it.
  return 0;
}
