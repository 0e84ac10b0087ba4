// One setup for every driver (core/session/session_setup.hpp): the deadman's bound for a real
// robot link, and a cell file read the same way by `serve --cell` and the desktop app.
#include <gtest/gtest.h>

#include <cmath>

#include "core/cell/cell_file.hpp"
#include "core/session/session_setup.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

SessionSetup withLink(LinkSpec::Kind kind, double hand_timeout_s) {
  SessionSetup setup;
  setup.robot.kind = kind;
  setup.robot.host = "0.0.0.0";
  setup.robot.port = 49152;
  setup.session.hand_timeout_s = hand_timeout_s;
  return setup;
}

TEST(SessionSetup, ARealRobotLinkTakesAHandTimeoutOfAtMostTwoTenths) {
  EXPECT_EQ(test::errorText(validateSetup(withLink(LinkSpec::Kind::Rsi, 0.5))),
            "--hand-timeout 0.5 s is longer than 0.2 s, the most a real robot link (KUKA RSI "
            "0.0.0.0:49152) allows: lost tracking must stop the robot within it");
  EXPECT_NE(test::errorText(validateSetup(withLink(LinkSpec::Kind::Ros, 0.21))), "");
  EXPECT_EQ(test::errorText(validateSetup(withLink(LinkSpec::Kind::Rsi, 0.2))), "");
  EXPECT_EQ(test::errorText(validateSetup(withLink(LinkSpec::Kind::Simulated, 0.5))), "");
  EXPECT_EQ(test::errorText(validateSetup(withLink(LinkSpec::Kind::Simulated, 0.0))),
            "--hand-timeout must be positive");
  EXPECT_EQ(test::errorText(validateSetup(withLink(LinkSpec::Kind::Simulated, std::nan("")))),
            "--hand-timeout must be positive");
}

TEST(SessionSetup, ACellsRegistrationComesBackUnverifiedWithItsLinkAndScan) {
  Cell cell;
  cell.model_file = "/cells/kr5.urdf";
  cell.package_paths = {"/cells/pkgs"};
  cell.robot_link.kind = CellRobotLink::Kind::Rsi;
  cell.robot_link.host = "192.168.1.10";
  cell.robot_link.port = 49200;
  cell.robot_link.cycle_ms = 12;
  RobotPlacement r;
  r.kind = Placement::Registered;
  r.T_world_base = Eigen::Translation3d(1, 2, 0) * Eigen::Isometry3d::Identity();
  r.quality = "rms 7.9 mm";
  cell.registration = r;
  cell.scan_file = "/cells/scan.ply";
  bool has_link = false;
  const SessionSetup setup = setupFromCell(cell, &has_link);
  EXPECT_TRUE(has_link);
  EXPECT_EQ(setup.session.model_file, cell.model_file);
  EXPECT_EQ(setup.session.model.packages.package_paths, cell.package_paths);
  EXPECT_EQ(setup.robot.kind, LinkSpec::Kind::Rsi);
  EXPECT_EQ(setup.robot.host, "192.168.1.10");
  EXPECT_EQ(setup.robot.port, 49200);
  EXPECT_DOUBLE_EQ(setup.robot.cycle_s, 0.012);
  EXPECT_FALSE(setup.world_base);
  ASSERT_TRUE(setup.registration);  // restored as a registration to verify, not as accepted
  EXPECT_TRUE(setup.registration->T_world_base.isApprox(r.T_world_base));
  EXPECT_EQ(setup.registration->quality, "rms 7.9 mm");
  EXPECT_EQ(setup.scan_file, cell.scan_file);

  cell.registration->kind = Placement::Manual;
  cell.robot_link.kind = CellRobotLink::Kind::None;
  const SessionSetup manual = setupFromCell(cell, &has_link);
  EXPECT_FALSE(has_link);
  EXPECT_FALSE(manual.registration);
  ASSERT_TRUE(manual.world_base);
  EXPECT_TRUE(manual.world_base->isApprox(r.T_world_base));
}

TEST(SessionSetup, ARaisedTcpCapOrNoCapIsNeverRestoredAtStart) {
  EXPECT_EQ(restoredTcpSpeedCap(0.1), 0.1);
  EXPECT_EQ(restoredTcpSpeedCap(0.25), 0.25);
  EXPECT_EQ(restoredTcpSpeedCap(2.0), 0.25);  // raised: for the session it was raised in only
  EXPECT_EQ(restoredTcpSpeedCap(0.0), 0.25);  // "off"
  EXPECT_EQ(restoredTcpSpeedCap(-1.0), 0.25);
  EXPECT_EQ(restoredTcpSpeedCap(std::nan("")), 0.25);
}

}  // namespace
}  // namespace hg
