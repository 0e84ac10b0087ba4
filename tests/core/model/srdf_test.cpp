// Named poses from the SRDF: the bundled KR 5's home read through the URDF and the xacro routes,
// where the SRDF is looked for, the home pose without one, and one message per defect with the
// file, the line and the element. This file and the SRDF itself are the only places the KR 5's
// home is written down.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/error.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/srdf.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::Pair;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The SRDF's error message for `text` against the bundled KR 5 ("" when it parses).
std::string srdfError(const std::string& text) {
  try {
    parseSrdf(text, "cell.srdf", test::kr5().model);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

std::string state(const std::string& joints) {
  return "<robot name=\"kuka_kr5_arc\">\n<group_state name=\"home\" group=\"manipulator\">\n" +
         joints + "\n</group_state>\n</robot>\n";
}

TEST(Srdf, TheBundledKr5sHomeIsKukasHomeByEitherRoute) {
  const fs::path urdf = test::kr5Urdf();
  EXPECT_EQ(srdfBeside(urdf), urdf.parent_path() / "kr5_arc.srdf");
  for (const fs::path& file : {urdf, urdf.parent_path() / "kr5_arc.xacro"}) {
    ModelLoadSettings settings;
    settings.load_meshes = false;
    const RobotModel model = loadRobotModel(file, settings);
    EXPECT_EQ(model.semantic_file, urdf.parent_path() / "kr5_arc.srdf") << file;
    ASSERT_EQ(model.named_poses.size(), 1u) << file;
    EXPECT_EQ(model.named_poses[0].name, "home");
    EXPECT_EQ(model.named_poses[0].group, "manipulator");
    const KinematicModel kinematics = KinematicModel::build(model, findChain(model));
    const HomePose home = homePose(model, kinematics);
    EXPECT_TRUE(home.from_srdf);
    EXPECT_EQ(home.source, "home in kr5_arc.srdf");
    Eigen::VectorXd kuka(6);  // KUKA's home: A1 0°, A2 −90°, A3 90°, A4 0°, A5 90°, A6 0°
    kuka << 0, -90 * kDeg, 90 * kDeg, 0, 90 * kDeg, 0;
    EXPECT_LT((home.q - kuka).cwiseAbs().maxCoeff(), 1e-15) << file;
  }
}

TEST(Srdf, IsFoundBesideTheModelOrInTheConfigFolderAndCanBeGiven) {
  const fs::path root = fs::temp_directory_path() / "hg_srdf_beside";
  fs::remove_all(root);
  fs::create_directories(root / "urdf");
  fs::create_directories(root / "config");
  const auto touch = [](const fs::path& f) { std::ofstream(f) << "<robot/>"; };
  EXPECT_EQ(srdfBeside(root / "urdf/arm.urdf.xacro"), fs::path());
  touch(root / "config/arm.srdf");
  EXPECT_EQ(srdfBeside(root / "urdf/arm.urdf.xacro"), root / "config/arm.srdf");
  touch(root / "urdf/arm.srdf");  // beside wins over ../config
  EXPECT_EQ(srdfBeside(root / "urdf/arm.urdf.xacro"), root / "urdf/arm.srdf");
  EXPECT_EQ(srdfBeside(root / "urdf/arm.xacro"), root / "urdf/arm.srdf");
  EXPECT_EQ(srdfBeside(root / "urdf/arm.urdf"), root / "urdf/arm.srdf");
  EXPECT_EQ(srdfBeside(root / "urdf/other.urdf"), fs::path());

  // Given explicitly: another home for the KR 5.
  const fs::path given =
      test::writeTemp("given.srdf", state("<joint name=\"joint_a1\" value=\"0.5\"/>\n"
                                          "<joint name=\"joint_a3\" value=\"1.0\"/>"));
  ModelLoadSettings settings;
  settings.load_meshes = false;
  settings.srdf_file = given;
  const RobotModel model = loadRobotModel(test::kr5Urdf(), settings);
  EXPECT_EQ(model.semantic_file, given);
  EXPECT_THAT(model.named_poses[0].joints,
              ElementsAre(Pair("joint_a1", 0.5), Pair("joint_a3", 1.0)));
  const KinematicModel kinematics = KinematicModel::build(model, findChain(model));
  // Joints the state leaves out are at zero, clamped into their limits.
  const Eigen::VectorXd q = homePose(model, kinematics).q;
  EXPECT_EQ(q, kinematics.clampToLimits((Eigen::VectorXd(6) << 0.5, 0, 1.0, 0, 0, 0).finished()));
  fs::remove_all(root);
}

TEST(Srdf, WithoutOneHomeIsZeroWithinTheLimitsAndSaysSo) {
  const auto& arm = test::sevenDof();  // tests/data/robots: no SRDF beside it
  EXPECT_TRUE(arm.model.semantic_file.empty());
  const HomePose home = homePose(arm.model, arm.kinematics);
  EXPECT_FALSE(home.from_srdf);
  EXPECT_EQ(home.q, arm.kinematics.clampToLimits(Eigen::VectorXd::Zero(arm.kinematics.dof())));
  EXPECT_EQ(home.source,
            "no SRDF beside the model: home is every joint at zero, within its limits");
}

TEST(Srdf, EachDefectIsOneMessageWithTheFileLineAndElement) {
  EXPECT_EQ(srdfError(state("<joint name=\"joint_a1\" value=\"0\"/>")), "");
  EXPECT_EQ(srdfError("<robot><group_state name=\"home\">"),
            "cell.srdf:1: xml: malformed XML: XML_ERROR_MISMATCHED_ELEMENT");
  EXPECT_EQ(srdfError("<semantic/>"), "cell.srdf:1: robot: no <robot> root element");
  EXPECT_EQ(srdfError(state("<joint name=\"joint_a9\" value=\"0\"/>")),
            "cell.srdf:3: group_state 'home' joint 'joint_a9': not a movable joint of the model "
            "'kuka_kr5_arc'");
  EXPECT_EQ(srdfError(state("<joint name=\"joint_a2\" value=\"-3.5\"/>")),
            "cell.srdf:3: group_state 'home' joint 'joint_a2': value -3.5 is outside the joint's "
            "limits [-3.142, 1.134]");
  EXPECT_EQ(
      srdfError(state("<joint name=\"joint_a1\" value=\"zero\"/>")),
      "cell.srdf:3: group_state 'home' joint 'joint_a1': value 'zero' is not a finite number");
  EXPECT_EQ(srdfError(state("<joint name=\"joint_a1\" value=\"0\"/>\n"
                            "<joint name=\"joint_a1\" value=\"0.1\"/>")),
            "cell.srdf:4: group_state 'home' joint 'joint_a1': named twice in the group state");
  EXPECT_EQ(srdfError(state("")), "cell.srdf:2: group_state 'home': names no joint");
  EXPECT_EQ(srdfError("<robot>\n<group_state name=\"home\"><joint name=\"joint_a1\" value=\"0\"/>"
                      "</group_state>\n<group_state name=\"home\"><joint name=\"joint_a1\" "
                      "value=\"0\"/></group_state>\n</robot>"),
            "cell.srdf:3: group_state 'home': a second group state of that name");
  // A defective SRDF beside a model fails the model's load, naming the SRDF.
  const fs::path root = fs::temp_directory_path() / "hg_srdf_bad";
  fs::create_directories(root);
  fs::copy_file(test::kr5Urdf(), root / "kr5_arc.urdf", fs::copy_options::overwrite_existing);
  std::ofstream(root / "kr5_arc.srdf") << state("<joint name=\"joint_a9\" value=\"0\"/>");
  ModelLoadSettings settings;
  settings.load_meshes = false;
  try {
    loadRobotModel(root / "kr5_arc.urdf", settings);
    ADD_FAILURE() << "loaded";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), (root / "kr5_arc.srdf").string());
    EXPECT_EQ(e.line(), 3);
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace hg
