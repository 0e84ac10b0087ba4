// Fuzz target: URDF text through urdfdom and our validation (parseRobotModel without meshes, so
// that no file named by the input is opened). A model that loads is internally consistent.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.hpp"
#include "core/model/model_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  hg::ModelLoadSettings settings;
  settings.load_meshes = false;
  settings.packages.use_ros_package_path = false;
  try {
    const hg::RobotModel model = hg::parseRobotModel(xml, "fuzz.urdf", settings);
    (void)model;
  } catch (const hg::LoadError&) {
  }
  return 0;
}
