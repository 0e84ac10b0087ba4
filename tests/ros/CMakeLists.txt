# ROS bridge tests (label ros). C++17 like ros_bridge's ROS files: Debian's generated ROS messages do
# not compile as C++20. A test skips (GTEST_SKIP, reported as skipped) when rosmaster is missing.
find_program(HG_ROSMASTER rosmaster)
if(NOT HG_ROSMASTER)
  set(HG_ROSMASTER "")
endif()

add_executable(hg_fake_ros_robot fake_ros_control_robot.cpp)
set_target_properties(hg_fake_ros_robot PROPERTIES CXX_STANDARD 17)
target_link_libraries(hg_fake_ros_robot PRIVATE hg_ros_deps)
hg_set_warnings(hg_fake_ros_robot)

add_executable(hg_ros_tests ros_link_test.cpp ros_node_test.cpp ros_test_support.cpp
               ../support/cli_runner.cpp ../support/guidance_tracks.cpp)
set_target_properties(hg_ros_tests PROPERTIES CXX_STANDARD 17)
target_link_libraries(hg_ros_tests PRIVATE handguide::core hg_test_support hg_ros_deps
                      GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(hg_ros_tests PRIVATE HG_CLI_PATH="$<TARGET_FILE:handguide-cli>"
                           HG_FAKE_ROBOT_PATH="$<TARGET_FILE:hg_fake_ros_robot>"
                           HG_ROSMASTER_PATH="${HG_ROSMASTER}")
add_dependencies(hg_ros_tests handguide-cli hg_fake_ros_robot)
hg_set_warnings(hg_ros_tests)
# Serial: real-time loops and a rosmaster each; the skip shows as skipped.
gtest_discover_tests(hg_ros_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS ros RUN_SERIAL TRUE TIMEOUT 180
                                SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
