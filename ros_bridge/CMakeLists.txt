# handguide::ros — the ROS 1 bridge (Debian's roscpp, tf2_ros, rosbag): RosLink, a RobotLink for
# ros_control robots; RosNode, HandGuide as a ROS node (joint states, tf, scan, markers, status,
# hand topics, rosbag); and the process-wide ROS runtime they share. Core never sees ROS: the
# ROS headers stay in the .cpp files, and the link reaches core through registerLinkMaker().
#
# Two layers, because Debian's generated ROS messages do not compile as C++20 (they use
# std::allocator<void>::rebind): handguide_ros_transport holds every file that includes ROS and
# is C++17; handguide_ros (ros_node.cpp, C++20) ties the transport to the Session.
add_library(handguide_ros_transport STATIC ros_runtime.cpp ros_link.cpp ros_node_messages.cpp
            ros_node_transport.cpp)
set_target_properties(handguide_ros_transport PROPERTIES CXX_STANDARD 17
                      OUTPUT_NAME handguide-ros-transport)
target_include_directories(handguide_ros_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handguide_ros_transport PUBLIC handguide::core PRIVATE hg_ros_deps)
hg_set_warnings(handguide_ros_transport)

add_library(handguide_ros STATIC ros_node.cpp)
add_library(handguide::ros ALIAS handguide_ros)
set_target_properties(handguide_ros PROPERTIES OUTPUT_NAME handguide-ros)
target_link_libraries(handguide_ros PUBLIC handguide::core handguide_ros_transport
                      PRIVATE nlohmann_json::nlohmann_json)
hg_set_warnings(handguide_ros)
