find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
include(GoogleTest)

add_library(hg_test_support STATIC support/test_paths.cpp support/robots.cpp
            support/heap_counter.cpp)
target_include_directories(hg_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hg_test_support PUBLIC handguide::core handguide::synthetic)
target_compile_definitions(hg_test_support PRIVATE HG_RESOURCE_DIR="${HG_RESOURCE_DIR}"
                           HG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
hg_set_warnings(hg_test_support)

# KDL, the independent reference for kinematics tests and benchmarks (tests only).
find_package(orocos_kdl REQUIRED)
find_library(HG_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_library(HG_TINYXML_LIBRARY tinyxml REQUIRED)
find_package(urdfdom REQUIRED)
add_library(hg_kdl_reference STATIC support/kdl_reference.cpp support/push_pull_reference.cpp)
target_link_libraries(hg_kdl_reference PUBLIC ${HG_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES}
                      ${HG_TINYXML_LIBRARY} urdfdom::urdfdom_model hg_test_support Eigen3::Eigen)
target_include_directories(hg_kdl_reference PUBLIC ${orocos_kdl_INCLUDE_DIRS})

# tests/core/<capability>/*_test.cpp → one test program per capability: hg_<capability>_tests.
set(HG_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
file(GLOB test_capabilities LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/core"
     CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*")
foreach(capability IN LISTS test_capabilities)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/${capability}/*.cpp")
  if(NOT sources)
    continue()
  endif()
  set(target hg_${capability}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE handguide::core hg_test_support GTest::gtest_main
                        GTest::gmock)
  hg_set_warnings(${target})
  if(capability STREQUAL "kinematics" OR capability STREQUAL "guidance")
    target_link_libraries(${target} PRIVATE hg_kdl_reference)
  endif()
  if(capability STREQUAL "link")
    # tinyxml2 reads the generated KUKA package's XML (an independent parser).
    pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
    target_link_libraries(${target} PRIVATE PkgConfig::TINYXML2)
  endif()
  if(capability STREQUAL "headset")
    # ZBar decodes the pairing QR code: a decoder independent of the OpenCV encoder.
    pkg_check_modules(ZBAR REQUIRED IMPORTED_TARGET zbar)
    target_link_libraries(${target} PRIVATE PkgConfig::ZBAR)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${capability})
endforeach()

if(HG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# End-to-end tests drive the real handguide-cli binary.
file(GLOB e2e_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp")
if(e2e_sources)
  add_executable(hg_e2e_tests ${e2e_sources} support/cli_runner.cpp support/guidance_tracks.cpp)
  target_link_libraries(hg_e2e_tests PRIVATE handguide::core hg_test_support hg_kdl_reference
                        GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(hg_e2e_tests PRIVATE HG_CLI_PATH="$<TARGET_FILE:handguide-cli>"
                             HG_PROJECT_VERSION="${PROJECT_VERSION}")
  add_dependencies(hg_e2e_tests handguide-cli)
  hg_set_warnings(hg_e2e_tests)
  # Serial: these start real processes with real-time loops that must not share the cores.
  gtest_discover_tests(hg_e2e_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e RUN_SERIAL TRUE)
endif()

add_subdirectory(fuzz) # the fuzz targets' corpus replays (label fuzz)
add_subdirectory(docs) # links, anchors and paths of the documents; docs/cli.md against --help

# Translations: lupdate on the sources must leave no unfinished German entry
# (translations/update-ts --check runs it on a temporary copy).
find_program(HG_LUPDATE NAMES lupdate PATHS /usr/lib/qt6/bin NO_DEFAULT_PATH)
if(HG_LUPDATE)
  add_test(NAME translations_complete
           COMMAND ${PROJECT_SOURCE_DIR}/translations/update-ts --check)
  set_tests_properties(translations_complete PROPERTIES LABELS translations
                       ENVIRONMENT "LUPDATE=${HG_LUPDATE}")
endif()

# Packaging: the desktop file and the AppStream metainfo validate, and the .deb (built by
# CPack from this build folder) holds the programs, resources and translations and runs from
# its own prefix.
find_program(HG_DESKTOP_FILE_VALIDATE desktop-file-validate)
find_program(HG_APPSTREAMCLI appstreamcli)
if(HG_DESKTOP_FILE_VALIDATE)
  add_test(NAME desktop_file_valid COMMAND ${HG_DESKTOP_FILE_VALIDATE}
                                           ${PROJECT_SOURCE_DIR}/packaging/handguide.desktop)
  set_tests_properties(desktop_file_valid PROPERTIES LABELS packaging)
endif()
if(HG_APPSTREAMCLI)
  add_test(NAME appstream_metainfo_valid
           COMMAND ${HG_APPSTREAMCLI} validate --no-net
                   ${PROJECT_SOURCE_DIR}/packaging/io.github.handguide.HandGuide.metainfo.xml)
  set_tests_properties(appstream_metainfo_valid PROPERTIES LABELS packaging)
endif()
if(HG_BUILD_GUI)
  add_test(NAME package_deb COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/check_deb.sh
                                    ${CMAKE_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(package_deb PROPERTIES LABELS packaging TIMEOUT 600 RUN_SERIAL TRUE)
endif()

# The ROS bridge (label ros): each test starts its own rosmaster. Without ROS they are skipped
# (reported as skipped, never as passed).
if(HG_WITH_ROS)
  add_subdirectory(ros)
else()
  add_test(NAME ros_bridge_unavailable
           COMMAND sh -c "echo 'ROS tests skipped: built without HG_WITH_ROS (packaging/install-deps installs the ROS packages)'; exit 77")
  set_tests_properties(ros_bridge_unavailable PROPERTIES LABELS ros SKIP_RETURN_CODE 77)
endif()


# Includes run downward through the layers of docs/design.md#architecture, and core headers
# stay free of Qt, ROS, PCL, VTK, OpenCV, FCL, OpenVDB and octomap.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_layers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_layers.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS format)

# The formatting check runs with the suite: every C++ file must match .clang-format.
find_program(HG_CLANG_FORMAT clang-format)
if(HG_CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${HG_CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
  set_tests_properties(clang_format PROPERTIES LABELS format)
endif()
