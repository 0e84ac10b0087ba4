// One placement value (core/placement/robot_placement.hpp) from the registration to the cell
// file and back: an accepted registration's figures, bound and date reach a new Session through
// a saved and reopened cell exactly as the registration gave them, and an accept without a date
// is dated with the wall clock's UTC time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <regex>
#include <string>

#include "core/cell/cell_file.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/session/placement_keeper.hpp"
#include "core/session/session_events.hpp"
#include "core/session/session_runner.hpp"
#include "core/session/session_setup.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

/// A registration result with figures that no unit conversion keeps by chance.
RegistrationResult acceptedResult() {
  RegistrationResult r;
  r.T_world_base.linear() =
      Eigen::AngleAxisd(0.731, Eigen::Vector3d(0.1, -0.2, 1.0).normalized()).toRotationMatrix();
  r.T_world_base.translation() = Eigen::Vector3d(1.037, 0.651, -1.662);
  r.rms_mm = 1.8372;
  r.fitness = 0.9317;
  r.explained = 0.884;
  r.ambiguity = 0.123;
  r.bound_mm = 14.2531;
  r.bound_deg = 0.37193;
  r.gate.accepted = true;
  return r;
}

/// Seconds since the epoch of an ISO 8601 UTC date "YYYY-MM-DDTHH:MM:SSZ"; -1 when it is not one.
std::int64_t utcSeconds(const std::string& date) {
  static const std::regex iso(R"((\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2})Z)");
  std::smatch m;
  if (!std::regex_match(date, m, iso)) return -1;
  std::tm utc{};
  utc.tm_year = std::stoi(m[1]) - 1900;
  utc.tm_mon = std::stoi(m[2]) - 1;
  utc.tm_mday = std::stoi(m[3]);
  utc.tm_hour = std::stoi(m[4]);
  utc.tm_min = std::stoi(m[5]);
  utc.tm_sec = std::stoi(m[6]);
  if (utc.tm_mon > 11 || utc.tm_mday < 1 || utc.tm_mday > 31 || utc.tm_hour > 23 ||
      utc.tm_min > 59 || utc.tm_sec > 60)
    return -1;
  return static_cast<std::int64_t>(timegm(&utc));
}

std::int64_t wallClockSeconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

TEST(Placement, AnAcceptedRegistrationsFiguresBoundAndDateSurviveACellAndANewSession) {
  const RegistrationResult result = acceptedResult();
  SessionSettings settings;
  settings.model_file = test::kr5Urdf();
  Session first(settings);
  first.placement().acceptRegistration(registeredPlacement(result));
  const RobotPlacement accepted = first.placement().current();
  ASSERT_EQ(accepted.kind, Placement::Registered);
  // The figures are the result's, untouched; the keeper dated the accept.
  EXPECT_EQ(accepted.figures, (RegistrationFigures{1.8372, 0.9317, 14.2531, 0.37193}));
  EXPECT_EQ(accepted.quality, "rms 1.84 mm, fitness 0.932, explained 0.884, ambiguity 0.123");
  EXPECT_GT(utcSeconds(accepted.date_utc), 0) << accepted.date_utc;
  EXPECT_DOUBLE_EQ(first.placement().bound().translation_m, 0.0142531);
  EXPECT_DOUBLE_EQ(first.placement().bound().rotation_rad, 0.37193 * M_PI / 180.0);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hg-placement-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  Cell cell;
  cell.model_file = test::kr5Urdf();
  cell.robot_link.kind = CellRobotLink::Kind::None;
  cell.registration = accepted;
  saveCell(cell, dir / "cell.hgcell");
  const Cell reopened = loadCell(dir / "cell.hgcell");
  std::filesystem::remove_all(dir);

  // Restored into a new Session as every driver does (`serve --cell`, the app): one call.
  bool has_link = true;
  const SessionSetup setup = setupFromCell(reopened, &has_link);
  EXPECT_FALSE(has_link);
  Session second(setup.session);
  SessionRunner runner(second);
  const Result<void> started = runner.start(setup);
  ASSERT_TRUE(started) << started.error().text();
  const RobotPlacement& restored = second.placement().current();
  EXPECT_EQ(restored.kind, Placement::Unverified);
  EXPECT_TRUE(restored.T_world_base.matrix() == result.T_world_base.matrix())
      << "the pose must come back bitwise";
  EXPECT_EQ(restored.figures, accepted.figures);
  EXPECT_EQ(restored.figures.bound_mm, result.bound_mm);
  EXPECT_EQ(restored.figures.bound_deg, result.bound_deg);
  EXPECT_EQ(second.placement().bound(), first.placement().bound());
  EXPECT_EQ(restored.date_utc, accepted.date_utc);
  EXPECT_EQ(restored.quality, accepted.quality);
  runner.detach();
}

TEST(Placement, AnAcceptWithoutADateIsStampedWithTheUtcTimeAndAGivenDateIsKept) {
  ManualSessionClock clock;
  SessionEvents events(clock);
  PlacementKeeper keeper(
      events, [] { return true; }, [](StopReason) {});
  const Eigen::Isometry3d T(Eigen::Translation3d(0.4, -0.2, 0.0));

  const std::int64_t before = wallClockSeconds();
  keeper.acceptRegistration(test::registrationAt(T, "rms 3.0 mm"));
  const std::int64_t after = wallClockSeconds();
  const std::string& date = keeper.current().date_utc;
  const std::int64_t stamped = utcSeconds(date);
  ASSERT_GT(stamped, 0) << "not an ISO 8601 UTC date: '" << date << "'";
  EXPECT_GE(stamped, before) << date;
  EXPECT_LE(stamped, after) << date;

  // A date given with the registration is the registration's; a restore takes it as it was,
  // an empty one too (a cell file without a date); moving the hologram drops it.
  keeper.acceptRegistration(test::registrationAt(T, "rms 3.0 mm", {}, "2026-12-17T18:00:00Z"));
  EXPECT_EQ(keeper.current().date_utc, "2026-12-17T18:00:00Z");
  keeper.restoreRegistration(test::registrationAt(T, "rms 3.0 mm"));
  EXPECT_EQ(keeper.kind(), Placement::Unverified);
  EXPECT_EQ(keeper.current().date_utc, "");
  keeper.acceptRegistration(test::registrationAt(T, "rms 3.0 mm", {}, "2026-12-17T18:00:00Z"));
  keeper.setT_world_base(Eigen::Isometry3d::Identity());
  EXPECT_EQ(keeper.kind(), Placement::None);
  EXPECT_EQ(keeper.current().date_utc, "");
  EXPECT_EQ(keeper.current().figures, RegistrationFigures{});
}

}  // namespace
}  // namespace hg
