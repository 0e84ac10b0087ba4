#include "core/common/result.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/common/error.hpp"

namespace hg {
namespace {

Result<int> half(int n) {
  if (n % 2 != 0) return fail(ErrorKind::InvalidArgument, "n", std::to_string(n) + " is odd");
  return n / 2;
}

TEST(Result, CarriesTheValueOrTheErrorWithItsKindAndPlace) {
  const Result<int> four = half(8);
  ASSERT_TRUE(four);
  EXPECT_EQ(*four, 4);
  const Result<int> odd = half(7);
  ASSERT_FALSE(odd);
  EXPECT_EQ(odd.error().kind, ErrorKind::InvalidArgument);
  EXPECT_EQ(odd.error().where, "n");
  EXPECT_EQ(odd.error().text(), "n: 7 is odd");
  EXPECT_EQ(odd.value_or(-1), -1);
}

TEST(Result, HoldsMoveOnlyValuesAndVoid) {
  Result<std::unique_ptr<int>> owned = std::make_unique<int>(3);
  ASSERT_TRUE(owned);
  std::unique_ptr<int> taken = *std::move(owned);
  EXPECT_EQ(*taken, 3);
  const Result<void> done = ok();
  EXPECT_TRUE(done);
  const Result<void> refused = fail(ErrorKind::Refused, "", "headset 1 has control");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().text(), "headset 1 has control");
}

TEST(Result, AMessageThatOpensWithItsFieldIsShownAsItIs) {
  const Error port = invalidField("port", 70000, " must be in 1..65535");
  EXPECT_EQ(port.kind, ErrorKind::InvalidArgument);
  EXPECT_EQ(port.where, "port");
  EXPECT_EQ(port.message, "port = 70000 must be in 1..65535");
  EXPECT_EQ(port.text(), "port = 70000 must be in 1..65535");
  // A field that only begins the message's first word is not its subject.
  EXPECT_EQ(invalid("port", "ports are taken").text(), "port: ports are taken");
  EXPECT_EQ(invalid("motion", "cycle_s = 0 must be positive").text(),
            "motion: cycle_s = 0 must be positive");
  EXPECT_EQ(invalid("the trajectory has no waypoints").text(), "the trajectory has no waypoints");
}

TEST(Result, ALoadErrorKeepsItsFileLineAndElement) {
  const LoadError thrown("robot.urdf", 12, "joint 'a2'", "limit lower > upper");
  const Error e = Error::fromLoadError(thrown);
  EXPECT_EQ(e.kind, ErrorKind::Parse);
  EXPECT_EQ(e.where, "robot.urdf:12");
  EXPECT_EQ(e.message, "joint 'a2': limit lower > upper");
  EXPECT_EQ(e.text(), thrown.what());
}

}  // namespace
}  // namespace hg
