# handguide::core — the headless library. No Qt. Heavy libraries (PCL, assimp, urdfdom) are
# linked privately and stay out of the public headers.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
# FCL 0.7 (Debian libfcl-dev) for the collision world: private, headers only in core/collision/*.cpp.
find_package(fcl 0.7 REQUIRED)
# octomap's DynamicEDT3D (Debian libdynamicedt3d-dev): the scan's distance field for the check on
# every controller cycle; private, its header only in core/collision/scan_distance_field.cpp.
find_package(dynamicEDT3D REQUIRED)
# OpenCV: the pairing QR code (core/headset/pairing_qr.cpp); private, never in public headers.
find_package(OpenCV 4.5 REQUIRED COMPONENTS core objdetect)

# One folder per capability; every .cpp in it belongs to the library.
set(HG_CORE_CAPABILITIES common model kinematics guidance motion link registration trajectory
    placement kuka headset collision session cell)
set(HG_CORE_SOURCES)
foreach(capability IN LISTS HG_CORE_CAPABILITIES)
  file(GLOB capability_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${capability}/*.cpp")
  list(APPEND HG_CORE_SOURCES ${capability_sources})
endforeach()

add_library(handguide_core ${HG_CORE_SOURCES})
add_library(handguide::core ALIAS handguide_core)
set_target_properties(handguide_core PROPERTIES OUTPUT_NAME handguide-core
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(handguide_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/handguide>)
target_link_libraries(handguide_core
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model assimp::assimp PkgConfig::TINYXML2 nlohmann_json::nlohmann_json
          ${PCL_LIBRARIES} fcl opencv_core opencv_objdetect ${DYNAMICEDT3D_LIBRARIES})
# PCL headers only for the .cpp files that need them (never in public headers).
target_include_directories(handguide_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# OpenCV headers only where the QR code is drawn.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/headset/pairing_qr.cpp PROPERTIES
                            INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}")
target_compile_definitions(handguide_core PRIVATE ${PCL_DEFINITIONS})
hg_set_warnings(handguide_core)
# The sanitizer presets build the core as a unity build: 8 files per unit parse the heavy
# headers (Eigen, PCL, assimp) once per unit, which a cold sanitized build needs to fit CI.
option(HG_UNITY_CORE "Build handguide::core as a unity build (8 files per unit)" OFF)
if(HG_UNITY_CORE)
  set_target_properties(handguide_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

include(GNUInstallDirs)
install(TARGETS handguide_core EXPORT handguideTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/handguide/core
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT handguideTargets NAMESPACE handguide:: FILE handguideTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handguide)
