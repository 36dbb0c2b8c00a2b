// The one registry template (issue 24) behind basis functions, constraints, seeing and cloud models and
// objectives: built-ins registered on first use, a name taken already refused unless replacing (issue 23),
// an unknown name's error listing the known ones.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "fbsched/util/registry.hpp"

namespace fbsched::util {
namespace {

using F = std::function<int()>;

TEST(Registry, BuiltinsFirstDuplicatesRefusedUnlessReplacingUnknownNamesListed) {
  int loaded = 0;
  Registry<F>* self = nullptr;
  Registry<F> r("widget", [&] {
    ++loaded;
    self->add("one", [] { return 1; });
    self->add("two", [] { return 2; });
  });
  self = &r;
  EXPECT_EQ(loaded, 0);
  EXPECT_EQ(r.get("two")(), 2);
  EXPECT_EQ(loaded, 1);
  try {
    r.add("one", [] { return 11; });
    FAIL() << "a duplicate name was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a widget named 'one' is registered already"), std::string::npos);
  }
  EXPECT_EQ(r.get("one")(), 1);
  r.add(
      "one", [] { return 11; }, true);
  EXPECT_EQ(r.get("one")(), 11);
  r.add("three", [] { return 3; });
  EXPECT_EQ(r.names(), (std::vector<std::string>{"one", "three", "two"}));
  try {
    r.get("four");
    FAIL() << "an unknown name was found";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "unknown widget 'four' (known: one, three, two)");
  }
  EXPECT_THROW(r.add("", [] { return 0; }), Error);
  EXPECT_EQ(loaded, 1);
}

}  // namespace
}  // namespace fbsched::util
