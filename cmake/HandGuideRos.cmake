# Finds Debian's ROS 1 packages for the ROS bridge (ros_bridge) and sets HG_WITH_ROS's default:
# on when everything is found. Everything found lands in the imported target hg_ros_deps.
# Debian's generated ROS 1 messages use std::allocator<void>::rebind, which C++20 removed: the
# files that include ROS headers compile as C++17 (ros_bridge/CMakeLists.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HG_ROS_PC QUIET IMPORTED_TARGET GLOBAL roscpp tf2_ros)
find_library(HG_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(HG_ROSLZ4_LIBRARY roslz4)
# rosbag/bag.h includes pluginlib, which includes class_loader, rcpputils, rcutils and
# ament_index_cpp (Debian's are the ROS 2 ones); Debian nests each one folder deeper than they
# include each other.
set(HG_ROS_NESTED_INCLUDE_DIRS)
set(hg_ros_nested_missing)
foreach(pair pluginlib:pluginlib/class_loader.hpp
             class_loader:class_loader/multi_library_class_loader.hpp
             rcpputils:rcpputils/shared_library.hpp rcutils:rcutils/allocator.h
             ament_index_cpp:ament_index_cpp/get_package_prefix.hpp)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 folder)
  list(GET pair 1 header)
  find_path(HG_ROS_NESTED_${folder} ${header} PATH_SUFFIXES ${folder})
  if(HG_ROS_NESTED_${folder})
    list(APPEND HG_ROS_NESTED_INCLUDE_DIRS ${HG_ROS_NESTED_${folder}})
  else()
    list(APPEND hg_ros_nested_missing ${header})
  endif()
endforeach()
set(hg_ros_missing)
foreach(header sensor_msgs/JointState.h sensor_msgs/PointCloud2.h trajectory_msgs/JointTrajectory.h
               std_msgs/Float64MultiArray.h geometry_msgs/PointStamped.h
               visualization_msgs/MarkerArray.h tf2_msgs/TFMessage.h rosbag/bag.h)
  string(MAKE_C_IDENTIFIER "HG_ROS_HEADER_${header}" var)
  find_path(${var} ${header})
  if(NOT ${var})
    list(APPEND hg_ros_missing ${header})
  endif()
endforeach()
if(NOT HG_ROS_PC_FOUND)
  list(APPEND hg_ros_missing "roscpp/tf2_ros (pkg-config)")
endif()
list(APPEND hg_ros_missing ${hg_ros_nested_missing})
foreach(var HG_ROSBAG_STORAGE_LIBRARY HG_ROSLZ4_LIBRARY)
  if(NOT ${var})
    list(APPEND hg_ros_missing ${var})
  endif()
endforeach()

if(hg_ros_missing)
  set(HG_ROS_FOUND OFF)
else()
  set(HG_ROS_FOUND ON)
endif()
option(HG_WITH_ROS "Build the ROS 1 bridge (RosLink, the ROS node, rosbag recording)"
       ${HG_ROS_FOUND})
if(HG_WITH_ROS AND NOT HG_ROS_FOUND)
  message(FATAL_ERROR "HG_WITH_ROS is on, but these ROS pieces are missing: ${hg_ros_missing} "
                      "(packaging/install-deps installs them)")
endif()
if(HG_WITH_ROS)
  add_library(hg_ros_deps INTERFACE IMPORTED GLOBAL)
  target_link_libraries(hg_ros_deps INTERFACE PkgConfig::HG_ROS_PC ${HG_ROSBAG_STORAGE_LIBRARY}
                        ${HG_ROSLZ4_LIBRARY})
  target_include_directories(hg_ros_deps SYSTEM INTERFACE ${HG_ROS_NESTED_INCLUDE_DIRS})
  message(STATUS "HandGuide: ROS bridge on")
elseif(HG_ROS_FOUND)
  message(STATUS "HandGuide: ROS bridge off (HG_WITH_ROS=OFF)")
else()
  message(STATUS "HandGuide: ROS bridge off (missing: ${hg_ros_missing})")
endif()
