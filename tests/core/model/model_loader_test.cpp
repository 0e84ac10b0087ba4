// The robot-model loader: the bundled KR 5, the xacro route, and one clear message per defect.
#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/model_loader.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

/// A small valid two-joint robot; tests break one thing at a time with replace().
constexpr const char* kGoodUrdf = R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="arm">
    <visual><geometry><box size="0.1 0.1 0.5"/></geometry></visual>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="10"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="arm"/><child link="tip"/>
    <origin xyz="0 0 0.5"/>
  </joint>
</robot>
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Loads `urdf` from a temporary file and returns the LoadError message ("" when it loads).
std::string loadError(const std::string& urdf, const std::string& name = "robot.urdf") {
  const auto file = test::writeTemp("loader/" + name, urdf);
  try {
    loadRobotModel(file);
  } catch (const LoadError& e) {
    const std::string message = e.what();
    const std::string prefix = file.string();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message does not start with the file: " << message;
    return message.substr(prefix.size());
  }
  return "";
}

TEST(ModelLoader, Kr5LoadsWithTheReferenceFigures) {
  const auto& robot = test::kr5();
  EXPECT_EQ(robot.model.name, "kuka_kr5_arc");
  EXPECT_EQ(robot.kinematics.dof(), 6);
  EXPECT_TRUE(robot.model.warnings.empty());
  EXPECT_TRUE(robot.model.opw.has_value());
  for (const char* name :
       {"base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"}) {
    const Link& link = robot.model.links[robot.model.linkIndex(name)];
    ASSERT_EQ(link.visuals.size(), 1u) << name;
    ASSERT_EQ(link.collisions.size(), 1u) << name;
    EXPECT_FALSE(link.visuals[0].mesh.empty());
    EXPECT_FALSE(link.collisions[0].mesh.empty());
    EXPECT_LT(link.visuals[0].mesh.maxExtent(), 1.0) << name;  // metres, not millimetres
  }
  const Joint& a1 = robot.model.joints[robot.model.jointIndex("joint_a1")];
  EXPECT_TRUE(a1.T_parent_joint.translation().isApprox(Eigen::Vector3d(0, 0, 0.4)));
}

TEST(ModelLoader, Kr5XacroExpandsToTheSameRobotAsTheUrdf) {
  const auto xacro_file = test::resourceDir() / "robots/kr5_arc/urdf/kr5_arc.xacro";
  const RobotModel from_xacro = loadRobotModel(xacro_file);
  const RobotModel& from_urdf = test::kr5().model;
  EXPECT_EQ(from_xacro.name, from_urdf.name);
  ASSERT_EQ(from_xacro.joints.size(), from_urdf.joints.size());
  for (const Joint& joint : from_urdf.joints) {
    const int j = from_xacro.jointIndex(joint.name);
    ASSERT_GE(j, 0) << joint.name;
    const Joint& other = from_xacro.joints[j];
    EXPECT_TRUE(other.T_parent_joint.isApprox(joint.T_parent_joint, 1e-12)) << joint.name;
    EXPECT_NEAR(other.lower, joint.lower, 1e-12) << joint.name;
    EXPECT_NEAR(other.upper, joint.upper, 1e-12) << joint.name;
    EXPECT_NEAR(other.velocity_limit, joint.velocity_limit, 1e-12) << joint.name;
  }
  const int link_2 = from_xacro.linkIndex("link_2");
  ASSERT_GE(link_2, 0);
  EXPECT_EQ(from_xacro.links[link_2].visuals.size(), 1u);
}

TEST(ModelLoader, GoodUrdfLoadsWithPrimitives) {
  const auto file = test::writeTemp("loader/good.urdf", kGoodUrdf);
  const RobotModel model = loadRobotModel(file);
  ASSERT_EQ(model.links.size(), 3u);
  const Link& arm = model.links[model.linkIndex("arm")];
  ASSERT_EQ(arm.visuals.size(), 1u);
  EXPECT_EQ(arm.visuals[0].kind, GeometryKind::Box);
  EXPECT_NEAR(arm.visuals[0].mesh.area(), 2 * (0.01 + 0.05 + 0.05), 1e-6);
  const Chain chain = findChain(model);
  EXPECT_EQ(model.links[chain.tip_link].name, "tip");
  EXPECT_EQ(chain.movable_joints.size(), 1u);
}

TEST(ModelLoaderErrors, MissingFile) {
  try {
    loadRobotModel("/nonexistent/robot.urdf");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/robot.urdf: file: file not found");
  }
}

TEST(ModelLoaderErrors, MalformedXmlNamesTheLine) {
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<link name=\"tip\"/>", "<link name=\"tip\">")),
            ":7: xml: malformed XML: XML_ERROR_MISMATCHED_ELEMENT");
}

TEST(ModelLoaderErrors, UnknownParentAndChildLinks) {
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<parent link=\"base\"/>", "<parent link=\"bsae\"/>")),
            ":8: joint 'shoulder': unknown parent link 'bsae'");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<child link=\"tip\"/>", "<child link=\"tpi\"/>")),
            ":13: joint 'wrist': unknown child link 'tpi'");
}

TEST(ModelLoaderErrors, CycleAndSeveralRoots) {
  // wrist: tip -> arm makes arm's parent twice.
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<child link=\"tip\"/>", "<child link=\"arm\"/>")),
            ":13: joint 'wrist': link 'arm' already has parent joint 'shoulder'");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<link name=\"tip\"/>",
                               "<link name=\"tip\"/><link name=\"stray\"/>")),
            ":7: robot: several root links: 'base' and 'stray'");
  // shoulder: tip -> arm and wrist: arm -> tip close a loop beside the root 'base'.
  const std::string cycle =
      replaced(kGoodUrdf, "<parent link=\"base\"/>", "<parent link=\"tip\"/>");
  EXPECT_EQ(loadError(cycle), ":8: joint 'shoulder': the joints form a cycle through link 'arm'");
}

TEST(ModelLoaderErrors, JointLimits) {
  // The published KR 5 revision with A4 lower = +350°: lower equal to upper.
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "lower=\"-1\"", "lower=\"1\"")),
            ":11: joint 'shoulder': lower limit 1 is not below upper limit 1");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, " velocity=\"2\"", "")),
            ":11: joint 'shoulder': movable joint needs a positive velocity limit, got ''");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "velocity=\"2\"", "velocity=\"0\"")),
            ":11: joint 'shoulder': movable joint needs a positive velocity limit, got '0'");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "type=\"revolute\"", "type=\"floating\"")),
            ":8: joint 'shoulder': unsupported joint type 'floating'");
}

TEST(ModelLoaderErrors, PrimitiveSizes) {
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "size=\"0.1 0.1 0.5\"", "size=\"0.1 -0.1 0.5\"")),
            ":5: link 'arm' box: size must be positive, got '0.1 -0.1 0.5'");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>",
                               "<cylinder radius=\"0\" length=\"1\"/>")),
            ":5: link 'arm' cylinder: radius must be positive, got '0'");
  EXPECT_EQ(loadError(replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>", "<sphere/>")),
            ":5: link 'arm' sphere: missing or non-numeric radius");
}

TEST(ModelLoaderErrors, MissingMeshNamesLinkUriAndFolders) {
  const std::string urdf = replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>",
                                    "<mesh filename=\"package://no_such_pkg/meshes/arm.stl\"/>");
  const std::string message = loadError(urdf);
  EXPECT_EQ(
      message.rfind(":4: link 'arm' mesh: cannot find 'package://no_such_pkg/meshes/arm.stl'; "
                    "searched package roots:",
                    0),
      0u)
      << message;
  const std::string relative =
      replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>", "<mesh filename=\"meshes/arm.stl\"/>");
  const std::string relative_message = loadError(relative);
  EXPECT_NE(relative_message.find("cannot find 'meshes/arm.stl'; searched: "), std::string::npos)
      << relative_message;
}

TEST(ModelLoaderErrors, EmptyAndCorruptMeshes) {
  const auto meshes = test::dataDir() / "meshes";
  for (const char* name : {"empty.stl", "garbage.stl", "truncated.stl"}) {
    const std::string urdf =
        replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>",
                 "<mesh filename=\"file://" + (meshes / name).string() + "\"/>");
    const std::string message = loadError(urdf, std::string("bad_mesh_") + name + ".urdf");
    EXPECT_EQ(message.rfind(":4: link 'arm' mesh 'file://", 0), 0u) << message;
    EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(ModelLoader, MillimetreMeshGetsAWarningNamingTheLink) {
  const auto mesh = test::dataDir() / "meshes/cube_mm.stl";
  const auto file =
      test::writeTemp("loader/mm.urdf", replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>",
                                                 "<mesh filename=\"" + mesh.string() + "\"/>"));
  const RobotModel model = loadRobotModel(file);
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_EQ(model.warnings[0].rfind("link 'arm': mesh '" + mesh.string() + "' spans 1000 m;", 0),
            0u)
      << model.warnings[0];
  // With the URDF scale the warning goes away.
  const auto scaled = test::writeTemp(
      "loader/mm_scaled.urdf",
      replaced(kGoodUrdf, "<box size=\"0.1 0.1 0.5\"/>",
               "<mesh filename=\"" + mesh.string() + "\" scale=\"0.001 0.001 0.001\"/>"));
  const RobotModel fixed = loadRobotModel(scaled);
  EXPECT_TRUE(fixed.warnings.empty());
  EXPECT_NEAR(fixed.links[fixed.linkIndex("arm")].visuals[0].mesh.maxExtent(), 1.0, 1e-6);
}

TEST(Chain, BaseAndTipOverrides) {
  const auto& model = test::kr5().model;
  const Chain chain = findChain(model, "link_2", "link_5");
  EXPECT_EQ(chain.movable_joints.size(), 3u);
  EXPECT_EQ(model.joints[chain.movable_joints[0]].name, "joint_a3");
  try {
    findChain(model, "link_5", "link_2");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("tip: link 'link_2' does not descend from 'link_5'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hg
