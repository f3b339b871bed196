// The two error channels: InputError names the source; GRIPSIM_DEMAND is armed in every build.
#include <gtest/gtest.h>

#include "gripsim/error.hpp"

using gripsim::InputError;
using gripsim::InternalError;

TEST(Error, InputErrorNamesTheSourceFirst) {
  const InputError e("duck.txt", "line 3: not a number");
  EXPECT_STREQ(e.what(), "duck.txt: line 3: not a number");
  EXPECT_EQ(e.source(), "duck.txt");
  EXPECT_EQ(e.problem(), "line 3: not a number");
}

TEST(Error, DemandIsArmedEvenWhereAssertIsCompiledOut) {
  // Release builds define NDEBUG; the demand must fire there too.
  const int three = 3;
  EXPECT_NO_THROW(GRIPSIM_DEMAND(three == 3));
  try {
    GRIPSIM_DEMAND(three == 4);
    FAIL() << "GRIPSIM_DEMAND(false) did not throw";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test_error.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("check failed: three == 4"), std::string::npos) << what;
  }
}
