
# handguide-cli: the headless tool and server (scripts and acceptance checks use it).
file(GLOB HG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_executable(handguide-cli ${HG_CLI_SOURCES})
target_link_libraries(handguide-cli PRIVATE handguide::core handguide::synthetic handguide::server
                      nlohmann_json::nlohmann_json)
target_compile_definitions(handguide-cli PRIVATE HG_RESOURCE_DIR="${HG_RESOURCE_DIR}"
                           HG_INSTALLED_RESOURCE_DIR="${CMAKE_INSTALL_PREFIX}/share/handguide"
                           HG_WEB_ROOT="${HG_WEB_ROOT}" HG_VERSION="${PROJECT_VERSION}")
hg_set_warnings(handguide-cli)
if(HG_WITH_ROS)
  target_link_libraries(handguide-cli PRIVATE handguide::ros)
  target_compile_definitions(handguide-cli PRIVATE HG_WITH_ROS=1)
endif()
install(TARGETS handguide-cli RUNTIME DESTINATION bin)

# handguide: the desktop app (Qt 6), on top of handguide::widgets.
if(TARGET handguide_widgets)
  # Qt's imported targets are per directory; see widgets/CMakeLists.txt for the Qt 5 caveat
  # (the versionless targets stay for Qt WebSockets and Qt HTTP Server).
  set(QT_NO_CREATE_VERSIONLESS_FUNCTIONS ON)
  find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGL Concurrent Network WebSockets
               HttpServer)
  add_executable(handguide gui/main.cpp gui/gui_options.cpp)
  target_link_libraries(handguide PRIVATE handguide::widgets)
  target_compile_definitions(handguide PRIVATE HG_VERSION="${PROJECT_VERSION}")
  hg_set_warnings(handguide)
  install(TARGETS handguide RUNTIME DESTINATION bin)
  install(FILES ${PROJECT_SOURCE_DIR}/packaging/handguide.desktop DESTINATION share/applications)
  install(FILES ${PROJECT_SOURCE_DIR}/packaging/io.github.handguide.HandGuide.metainfo.xml
          DESTINATION share/metainfo)
  install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/handguide.svg
          DESTINATION share/icons/hicolor/scalable/apps)
  if(HG_BUILD_TESTS)
    enable_testing()  # this directory is added before the top level enables testing
    # `handguide --screenshot FILE` writes a PNG of the main window (OpenGL needs an X server).
    add_test(NAME handguide_screenshot
             COMMAND ${CMAKE_COMMAND} -DHANDGUIDE=$<TARGET_FILE:handguide>
                     -DXVFB_RUN=${HG_XVFB_RUN} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/screenshot_test.png
                     -P ${PROJECT_SOURCE_DIR}/tests/widgets/check_screenshot.cmake)
    set_tests_properties(handguide_screenshot PROPERTIES
                         ENVIRONMENT "QT_QPA_PLATFORM=$<IF:$<BOOL:${HG_XVFB_RUN}>,${HG_GL_TEST_PLATFORM},offscreen>"
                         LABELS widgets RESOURCE_LOCK hg_xvfb TIMEOUT 120)
    # Qt 5 (from PCL's VTK) must not end up in the Qt 6 program.
    find_program(HG_READELF readelf)
    if(HG_READELF)
      add_test(NAME handguide_links_qt6_only
               COMMAND sh -c "! ${HG_READELF} -d \"$1\" | grep -q 'libQt5'" sh
                       $<TARGET_FILE:handguide>)
      set_tests_properties(handguide_links_qt6_only PROPERTIES LABELS widgets)
    endif()
  endif()
endif()
