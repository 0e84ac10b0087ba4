# handguide::bridge — the desktop app's Qt bridge to the core Session: the SessionController and
# its adapters (robot link, guidance, placement, scan, collision, headset server), the
# registration job, the replay controller, the trajectory document, cell files and the start-up.
# Qt Core and Gui only (and Qt Concurrent for the registration job), never Qt Widgets: its tests
# run without a display. Links handguide::core and handguide::server (never the other way).
# Only the Qt6:: targets and the qt6_ commands here (widgets/CMakeLists.txt says why).
set(QT_NO_CREATE_VERSIONLESS_FUNCTIONS ON)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Concurrent)

file(GLOB HG_BRIDGE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
add_library(handguide_bridge STATIC ${HG_BRIDGE_SOURCES})
add_library(handguide::bridge ALIAS handguide_bridge)
set_target_properties(handguide_bridge PROPERTIES AUTOMOC ON OUTPUT_NAME handguide-bridge)
target_include_directories(handguide_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handguide_bridge PUBLIC Qt6::Core Qt6::Gui Qt6::Concurrent handguide::server
                      handguide::core)
target_compile_definitions(handguide_bridge
  PRIVATE HG_RESOURCE_DIR="${HG_RESOURCE_DIR}"
          HG_INSTALLED_RESOURCE_DIR="${CMAKE_INSTALL_PREFIX}/share/handguide"
          HG_WEB_ROOT="${HG_WEB_ROOT}")
hg_set_warnings(handguide_bridge)

# Bridge tests (Qt Test, no widgets): the SessionController and its adapters on the offscreen
# platform.
if(HG_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  find_package(Qt6 REQUIRED COMPONENTS Test)
  function(hg_bridge_test name)
    add_executable(${name} "${PROJECT_SOURCE_DIR}/tests/bridge/${name}.cpp")
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE handguide::bridge Qt6::Test hg_test_support)
    hg_set_warnings(${name})
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS bridge TIMEOUT 300
                         ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    # Recordings journal into $XDG_STATE_HOME/handguide/autosave: the build tree's, not the user's.
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT
                 "XDG_STATE_HOME=${CMAKE_CURRENT_BINARY_DIR}/test-state/${name}")
  endfunction()
  hg_bridge_test(bridge_collision_test)
  hg_bridge_test(bridge_adapters_test)
endif()
