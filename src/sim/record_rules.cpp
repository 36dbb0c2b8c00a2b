#include "fbsched/sim/record_rules.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <string>
#include <type_traits>

#include "fbsched/sim/record_columns.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {
namespace {

void check_number(const ColumnRule& r, double v) {
  if (!std::isfinite(v)) throw Error(fmt::format("column {}: {} is not finite", r.name, v));
  if (!(v >= r.lo && v <= r.hi))
    throw Error(fmt::format("column {}: {} is out of range [{}, {}]", r.name, v, r.lo, r.hi));
}

void check_text(std::string_view column, const std::string& s) {
  if (s.find('\0') != std::string::npos) throw Error(fmt::format("column {}: text holds a NUL byte", column));
}

}  // namespace

void check_visit_row(const VisitRow& v) {
  for_each_column([&](const char* name, auto get) {
    using T = decltype(get(v));
    const std::string_view n(name);
    if constexpr (std::is_arithmetic_v<T>) {
      check_number(rule(n), static_cast<double>(get(v)));
    } else if (n == "band" || n == "filter") {
      // One letter or digit (sky::BandNames): which ones is the telescope's, checked where it is known.
      if (!std::isalnum(static_cast<unsigned char>(v.band)))
        throw Error(fmt::format("column {}: unknown band '{}'", n, v.band == '\0' ? '?' : v.band));
    } else {
      check_text(n, get(v));
    }
  });
}

void check_night_row(const NightRow& n) {
  check_number(rule("night"), n.night);
  if (n.status == "no_night") {  // no astronomical night (a polar summer): no times, nothing observed
    if (std::isfinite(n.start_mjd) || std::isfinite(n.end_mjd) || n.visits != 0)
      throw Error("column status: a no_night row has no start, end or visits");
    return;
  }
  check_number(rule("start_mjd"), n.start_mjd);
  if (!(std::isfinite(n.end_mjd) && n.end_mjd >= n.start_mjd && n.end_mjd <= n.start_mjd + 1.0))
    throw Error(
        fmt::format("column end_mjd: {} is not within a day after start_mjd {}", n.end_mjd, n.start_mjd));
  if (n.status != "observed" && n.status != "cloudy" && n.status != "downtime")
    throw Error(fmt::format("column status: '{:.20}' is not observed, cloudy or downtime", n.status));
  check_number(rule("visits"), n.visits);
  check_number(rule("open_s"), n.open_s);
}

void check_explanation_row(const ExplanationRow& e) {
  check_number(rule("observationId"), static_cast<double>(e.id));
  check_number(rule("cell"), e.cell);
  check_number(rule("cell"), e.dd_field);
  for (const auto* t : {&e.kind, &e.phi, &e.features, &e.excluded, &e.candidates})
    check_text("explanation", *t);
}

}  // namespace fbsched::sim
