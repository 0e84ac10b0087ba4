#include "core/model/model_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/error.hpp"
#include "core/model/mesh_io.hpp"
#include "core/model/primitives.hpp"
#include "core/model/srdf.hpp"
#include "core/model/xacro.hpp"

namespace hg {
namespace fs = std::filesystem;
namespace {

/// A mesh this large (metres) is almost certainly authored in millimetres.
constexpr double kMillimetreSuspicionExtent = 5.0;

/// Captures urdfdom's console_bridge messages instead of letting them reach stderr.
class CapturingOutputHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

/// Where things sit in the XML text, for messages that name a line.
struct XmlIndex {
  std::map<std::string, int> link_lines;
  std::map<std::string, int> joint_lines;
  int robot_line = 0;
};

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(file.string(), 0, "file", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string attr(const tinyxml2::XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  return value ? value : "";
}

/// Checks that do not need the model built yet: XML syntax, the tree, limits, primitive sizes.
/// Each failure names the line of the offending element.
XmlIndex validateXml(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw LoadError(file, doc.ErrorLineNum(), "xml",
                    std::string("malformed XML: ") + doc.ErrorName());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw LoadError(file, 1, "robot", "no <robot> root element");

  XmlIndex index;
  index.robot_line = robot->GetLineNum();
  for (auto* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const std::string name = attr(link, "name");
    if (name.empty()) throw LoadError(file, link->GetLineNum(), "link", "missing name attribute");
    if (!index.link_lines.emplace(name, link->GetLineNum()).second)
      throw LoadError(file, link->GetLineNum(), "link '" + name + "'", "duplicate link name");
    for (const char* kind : {"visual", "collision"}) {
      for (auto* g = link->FirstChildElement(kind); g; g = g->NextSiblingElement(kind)) {
        const auto* geometry = g->FirstChildElement("geometry");
        if (!geometry) continue;
        const auto* shape = geometry->FirstChildElement();
        if (!shape)
          throw LoadError(file, geometry->GetLineNum(), "link '" + name + "' geometry",
                          "empty <geometry>");
        const std::string shape_name = shape->Name();
        auto check_positive = [&](const char* attribute) {
          std::stringstream values(attr(shape, attribute));
          double v = 0;
          int count = 0;
          while (values >> v) {
            ++count;
            if (!(v > 0))
              throw LoadError(file, shape->GetLineNum(), "link '" + name + "' " + shape_name,
                              std::string(attribute) + " must be positive, got '" +
                                  attr(shape, attribute) + "'");
          }
          if (count == 0)
            throw LoadError(file, shape->GetLineNum(), "link '" + name + "' " + shape_name,
                            std::string("missing or non-numeric ") + attribute);
        };
        if (shape_name == "box") check_positive("size");
        if (shape_name == "sphere") check_positive("radius");
        if (shape_name == "cylinder") {
          check_positive("radius");
          check_positive("length");
        }
      }
    }
  }

  struct ParentJoint {
    std::string joint, parent_link;
  };
  std::map<std::string, ParentJoint> parent_of;  // child link -> its parent joint
  for (auto* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const std::string name = attr(joint, "name");
    const int line = joint->GetLineNum();
    const std::string element = "joint '" + name + "'";
    if (name.empty()) throw LoadError(file, line, "joint", "missing name attribute");
    if (!index.joint_lines.emplace(name, line).second)
      throw LoadError(file, line, element, "duplicate joint name");
    const std::string type = attr(joint, "type");
    if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed")
      throw LoadError(file, line, element, "unsupported joint type '" + type + "'");
    const auto* parent = joint->FirstChildElement("parent");
    const auto* child = joint->FirstChildElement("child");
    const std::string parent_link = parent ? attr(parent, "link") : "";
    const std::string child_link = child ? attr(child, "link") : "";
    if (!index.link_lines.count(parent_link))
      throw LoadError(file, line, element, "unknown parent link '" + parent_link + "'");
    if (!index.link_lines.count(child_link))
      throw LoadError(file, line, element, "unknown child link '" + child_link + "'");
    if (!parent_of.emplace(child_link, ParentJoint{name, parent_link}).second)
      throw LoadError(file, line, element,
                      "link '" + child_link + "' already has parent joint '" +
                          parent_of[child_link].joint + "'");
    if (type == "fixed") continue;

    const auto* limit = joint->FirstChildElement("limit");
    const double velocity = limit ? limit->DoubleAttribute("velocity", 0.0) : 0.0;
    if (!(velocity > 0) || !std::isfinite(velocity))
      throw LoadError(file, limit ? limit->GetLineNum() : line, element,
                      "movable joint needs a positive velocity limit, got '" +
                          (limit ? attr(limit, "velocity") : std::string("no <limit>")) + "'");
    if (type != "continuous") {
      const double lower = limit->DoubleAttribute("lower", 0.0);
      const double upper = limit->DoubleAttribute("upper", 0.0);
      if (!(lower < upper))
        throw LoadError(file, limit->GetLineNum(), element,
                        "lower limit " + attr(limit, "lower") + " is not below upper limit " +
                            attr(limit, "upper"));
    }
  }

  // Exactly one root, and every link reachable from it (no cycles).
  std::vector<std::string> roots;
  for (const auto& [link, line] : index.link_lines)
    if (!parent_of.count(link)) roots.push_back(link);
  if (roots.empty())
    throw LoadError(file, index.robot_line, "robot", "the joints form a cycle: no root link");
  if (roots.size() > 1)
    throw LoadError(file, index.link_lines[roots[1]], "robot",
                    "several root links: '" + roots[0] + "' and '" + roots[1] + "'");
  for (const auto& [link, parent] : parent_of) {
    std::set<std::string> seen;
    for (auto it = parent_of.find(link); it != parent_of.end();
         it = parent_of.find(it->second.parent_link))
      if (!seen.insert(it->first).second)
        throw LoadError(file, index.joint_lines[parent.joint], "joint '" + parent.joint + "'",
                        "the joints form a cycle through link '" + link + "'");
  }
  return index;
}

std::optional<OpwParameters> readOpw(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  doc.Parse(xml.c_str(), xml.size());
  const auto* e = doc.FirstChildElement("robot")->FirstChildElement("handguide_opw");
  if (!e) return std::nullopt;
  OpwParameters p;
  auto number = [&](const char* name) {
    double value = 0;
    if (e->QueryDoubleAttribute(name, &value) != tinyxml2::XML_SUCCESS)
      throw LoadError(file, e->GetLineNum(), "handguide_opw",
                      std::string("missing or bad ") + name);
    return value;
  };
  p.a1 = number("a1");
  p.a2 = number("a2");
  p.b = number("b");
  p.c1 = number("c1");
  p.c2 = number("c2");
  p.c3 = number("c3");
  p.c4 = number("c4");
  auto six = [&](const char* name, std::array<double, 6>& out) {
    std::stringstream values(attr(e, name));
    for (auto& v : out)
      if (!(values >> v))
        throw LoadError(file, e->GetLineNum(), "handguide_opw",
                        std::string(name) + " needs six numbers");
  };
  six("offsets", p.offsets);
  six("signs", p.signs);
  return p;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

class GeometryBuilder {
 public:
  GeometryBuilder(const PackageResolver& resolver, fs::path base_dir, std::string file,
                  RobotModel& model)
      : m_resolver(resolver),
        m_base_dir(std::move(base_dir)),
        m_file(std::move(file)),
        m_model(model) {}

  LinkGeometry build(const std::string& link, int line, const urdf::Geometry& geometry,
                     const urdf::Pose& origin) {
    LinkGeometry out;
    out.T_link_geometry = toIsometry(origin);
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        out.kind = GeometryKind::Box;
        out.source = "box";
        out.mesh = makeBox(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        out.kind = GeometryKind::Cylinder;
        out.source = "cylinder";
        out.mesh = makeCylinder(cylinder.radius, cylinder.length);
        break;
      }
      case urdf::Geometry::SPHERE: {
        out.kind = GeometryKind::Sphere;
        out.source = "sphere";
        out.mesh = makeSphere(static_cast<const urdf::Sphere&>(geometry).radius);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
        out.kind = GeometryKind::Mesh;
        out.source = mesh.filename;
        const auto resolved = m_resolver.resolve(mesh.filename, m_base_dir);
        if (!resolved)
          throw LoadError(m_file, line, "link '" + link + "' mesh",
                          "cannot find '" + mesh.filename + "'; " +
                              m_resolver.describeSearch(mesh.filename, m_base_dir));
        out.resolved_file = *resolved;
        const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        try {
          out.mesh = loadMesh(*resolved, {scale});
        } catch (const LoadError& e) {
          throw LoadError(m_file, line, "link '" + link + "' mesh '" + mesh.filename + "'",
                          e.what());
        }
        const double extent = out.mesh.maxExtent();
        if (extent > kMillimetreSuspicionExtent) {
          std::ostringstream warning;
          warning << "link '" << link << "': mesh '" << mesh.filename << "' spans " << extent
                  << " m; it looks like millimetres (scale=\"0.001 0.001 0.001\"?)";
          m_model.warnings.push_back(warning.str());
        }
        break;
      }
    }
    return out;
  }

 private:
  const PackageResolver& m_resolver;
  fs::path m_base_dir;
  std::string m_file;
  RobotModel& m_model;
};

}  // namespace

RobotModel parseRobotModel(const std::string& urdf_xml, const fs::path& origin,
                           const ModelLoadSettings& settings) {
  const std::string file = origin.string();
  XmlIndex index = validateXml(urdf_xml, file);

  CapturingOutputHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  console_bridge::restorePreviousOutputHandler();
  if (!urdf)
    throw LoadError(
        file, index.robot_line, "robot",
        capture.first_error.empty() ? "urdfdom rejected the description" : capture.first_error);

  RobotModel model;
  model.name = urdf->getName();
  model.source_file = origin;
  model.opw = readOpw(urdf_xml, file);

  // Links in depth-first tree order from the root, so parents come before children.
  std::vector<urdf::LinkConstSharedPtr> stack{urdf->getRoot()};
  while (!stack.empty()) {
    auto link = stack.back();
    stack.pop_back();
    model.links.push_back(Link{link->name, {}, {}});
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.push_back(*it);
  }
  model.root_link = 0;

  for (const auto& link : model.links) {
    const auto& urdf_link = urdf->links_.at(link.name);
    if (!urdf_link->parent_joint) continue;
    const auto& uj = *urdf_link->parent_joint;
    Joint joint;
    joint.name = uj.name;
    joint.parent_link = model.linkIndex(uj.parent_link_name);
    joint.child_link = model.linkIndex(uj.child_link_name);
    joint.T_parent_joint = toIsometry(uj.parent_to_joint_origin_transform);
    Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::Prismatic;
        break;
      default:
        joint.type = JointType::Fixed;
        break;
    }
    if (joint.isMovable()) {
      if (axis.norm() < 1e-12)
        throw LoadError(file, index.joint_lines[joint.name], "joint '" + joint.name + "'",
                        "zero-length axis");
      joint.axis = axis.normalized();
      joint.velocity_limit = uj.limits->velocity;
      joint.effort_limit = uj.limits->effort;
      if (joint.type == JointType::Continuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else {
        joint.lower = uj.limits->lower;
        joint.upper = uj.limits->upper;
      }
    }
    model.joints.push_back(joint);
  }

  if (settings.load_meshes) {
    const PackageResolver resolver(settings.packages, origin);
    GeometryBuilder builder(resolver, origin.parent_path(), file, model);
    for (auto& link : model.links) {
      const auto& urdf_link = *urdf->links_.at(link.name);
      const int line = index.link_lines[link.name];
      for (const auto& visual : urdf_link.visual_array) {
        if (!visual || !visual->geometry) continue;
        LinkGeometry g = builder.build(link.name, line, *visual->geometry, visual->origin);
        if (visual->material)
          g.rgba = Eigen::Vector4f(visual->material->color.r, visual->material->color.g,
                                   visual->material->color.b, visual->material->color.a);
        link.visuals.push_back(std::move(g));
      }
      for (const auto& collision : urdf_link.collision_array) {
        if (!collision || !collision->geometry) continue;
        link.collisions.push_back(
            builder.build(link.name, line, *collision->geometry, collision->origin));
      }
    }
  }
  return model;
}

std::string loadRobotXml(const fs::path& file, const ModelLoadSettings& settings) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw LoadError(file.string(), 0, "file", "file not found");
  if (file.extension() == ".xacro") {
    const PackageResolver resolver(settings.packages, file);
    XacroSettings xacro;
    xacro.args = settings.xacro_args;
    return expandXacro(file, resolver, xacro);
  }
  return readFile(file);
}

RobotModel loadRobotModel(const fs::path& file, const ModelLoadSettings& settings) {
  RobotModel model = parseRobotModel(loadRobotXml(file, settings), file, settings);
  const fs::path srdf = settings.srdf_file.empty() ? srdfBeside(file) : settings.srdf_file;
  if (!srdf.empty()) {
    model.named_poses = loadSrdf(srdf, model);
    model.semantic_file = srdf;
  }
  return model;
}

}  // namespace hg
