cmake_minimum_required(VERSION 3.25)
project(HandGuide VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Sensorless hand guidance of industrial robots")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HG_BUILD_GUI "Build the Qt widgets and the handguide desktop app" ON)
option(HG_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(HG_USE_CCACHE "Use ccache when it is installed" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HandGuideWarnings)

if(HG_USE_CCACHE)
  find_program(HG_CCACHE ccache)
  if(HG_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${HG_CCACHE}")
  endif()
endif()

# The `fuzz` preset (clang): only the libFuzzer targets and the parsers they exercise, with
# ASan and UBSan (tests/fuzz/CMakeLists.txt); nothing else is configured.
option(HG_BUILD_FUZZERS "Build only the libFuzzer targets (clang; the fuzz preset)" OFF)
if(HG_BUILD_FUZZERS)
  enable_testing()
  find_package(nlohmann_json 3.10 REQUIRED)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Where the bundled resources live; the CLI and tests find the KR 5 through it.
set(HG_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")
# Where the bundled web headset client lands in the build tree (served at / by the headset
# server when it holds an index.html).
set(HG_WEB_ROOT "${CMAKE_BINARY_DIR}/web")

# PCL at the top level, so its imported targets are visible to every directory that links
# handguide::core. Only the components we use, and without VTK: PCL finds it as an optional
# dependency of surface, and Debian's VTK drags in Qt 5 and MPI, which core must never see.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.12 REQUIRED COMPONENTS common search kdtree surface features filters
             registration sample_consensus)
find_package(nlohmann_json 3.10 REQUIRED)
include(HandGuideRos)  # HG_WITH_ROS: on when Debian's ROS 1 packages are found

add_subdirectory(core)
add_subdirectory(synthetic)
add_subdirectory(server)
if(HG_WITH_ROS)
  add_subdirectory(ros_bridge)
endif()
if(HG_BUILD_GUI)
  add_subdirectory(bridge)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(HG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(resources/web) # the web headset client's bundle and its tests (label web)

include(HandGuidePackaging)
