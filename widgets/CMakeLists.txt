# handguide::widgets — the Qt widgets of the desktop app: 3D viewport, panels, main window.
# Links handguide::bridge and handguide::core (never the other way); no PCL, OpenCV or VTK headers
# here.
# Only the Qt6:: targets and the qt6_ commands here: a Qt 5 found elsewhere in the tree (it came
# with PCL's VTK once) defines the versionless qt_ commands too. The versionless targets stay:
# Qt WebSockets and Qt HTTP Server (through handguide::server) name Qt::Core in their links.
set(QT_NO_CREATE_VERSIONLESS_FUNCTIONS ON)
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGL Concurrent Network WebSockets
             HttpServer Charts)
find_package(Qt6 QUIET COMPONENTS LinguistTools)

file(GLOB_RECURSE HG_WIDGETS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
add_library(handguide_widgets STATIC ${HG_WIDGETS_SOURCES})
add_library(handguide::widgets ALIAS handguide_widgets)
set_target_properties(handguide_widgets PROPERTIES AUTOMOC ON OUTPUT_NAME handguide-widgets)
# Should PCL's VTK ever put Qt 5 on the link line again (it did before the top level disabled
# VTK), CMake would move Qt6::Core behind it and Qt symbols could bind to Qt 5. So the Qt 6
# library files go first and --as-needed drops anything unused; the handguide_links_qt6_only
# test checks the result.
set(HG_QT6_FIRST)
foreach(qt_target Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGL Qt6::Concurrent
                  Qt6::Network Qt6::WebSockets Qt6::HttpServer Qt6::Charts)
  list(APPEND HG_QT6_FIRST "$<TARGET_LINKER_FILE:${qt_target}>")
endforeach()
target_link_libraries(handguide_widgets PUBLIC ${HG_QT6_FIRST} Qt6::OpenGL
                      Qt6::Widgets Qt6::Concurrent Qt6::Charts handguide::bridge handguide::core)
target_link_options(handguide_widgets INTERFACE "LINKER:--as-needed")
hg_set_warnings(handguide_widgets)

file(GLOB HG_ICONS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/icons/*.svg")
qt6_add_resources(handguide_widgets hg_icons PREFIX "/icons"
                  BASE "${PROJECT_SOURCE_DIR}/resources/icons" FILES ${HG_ICONS})

# translations/handguide_<lang>.ts → embedded .qm under :/i18n (English is the source language).
file(GLOB HG_TS_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/translations/handguide_*.ts")
if(Qt6LinguistTools_FOUND AND TARGET Qt6::lrelease AND HG_TS_FILES)
  # The lupdate target (update_translations) scans what translations/update-ts scans: these
  # widgets, the Qt bridge and every folder of app/ but the CLI (English by contract).
  file(GLOB_RECURSE HG_APP_TRANSLATED_SOURCES CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/app/*.cpp" "${PROJECT_SOURCE_DIR}/app/*.hpp")
  list(FILTER HG_APP_TRANSLATED_SOURCES EXCLUDE REGEX "/app/cli/")
  file(GLOB HG_BRIDGE_TRANSLATED_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/bridge/*.cpp"
       "${PROJECT_SOURCE_DIR}/bridge/*.hpp")
  qt6_add_translations(handguide_widgets TS_FILES ${HG_TS_FILES} RESOURCE_PREFIX "/i18n"
                      SOURCES ${HG_WIDGETS_SOURCES} ${HG_BRIDGE_TRANSLATED_SOURCES}
                              ${HG_APP_TRANSLATED_SOURCES}
                      INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}
                      LUPDATE_OPTIONS -no-obsolete -locations none)
  # The compiled .qm files install beside the resources too (the app uses the embedded ones).
  include(GNUInstallDirs)
  foreach(ts IN LISTS HG_TS_FILES)
    get_filename_component(qm_name "${ts}" NAME_WE)
    install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${qm_name}.qm"
            DESTINATION ${CMAKE_INSTALL_DATADIR}/handguide/translations)
  endforeach()
else()
  message(STATUS "Qt Linguist tools not found: the desktop app is built without translations")
endif()

# Widget tests (Qt Test). They run on the offscreen platform; OpenGL needs an X server there,
# so they run inside xvfb-run when it is installed (the GL tests skip without a context).
if(HG_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  find_package(Qt6 REQUIRED COMPONENTS Test)
  find_program(HG_XVFB_RUN xvfb-run)
  # Qt 6.4's offscreen platform cannot show a QOpenGLWidget at all ("not supported on this
  # platform"), so the tests with the 3D view use xcb on a virtual X server (Mesa llvmpipe).
  set(HG_GL_TEST_PLATFORM xcb CACHE STRING "Qt platform of the widget tests under xvfb-run")
  set(HG_WIDGET_TEST_DIR "${PROJECT_SOURCE_DIR}/tests/widgets")
  function(hg_widget_test name)
    cmake_parse_arguments(arg "DISPLAY" "" "SOURCES" ${ARGN})
    add_executable(${name} "${HG_WIDGET_TEST_DIR}/${name}.cpp" ${arg_SOURCES})
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE handguide::widgets Qt6::Test hg_test_support)
    hg_set_warnings(${name})
    if(arg_DISPLAY AND HG_XVFB_RUN)
      add_test(NAME ${name} COMMAND ${HG_XVFB_RUN} -a -s "-screen 0 1920x1200x24"
                                    $<TARGET_FILE:${name}>)
      set_tests_properties(${name} PROPERTIES RESOURCE_LOCK hg_xvfb
                           ENVIRONMENT "QT_QPA_PLATFORM=${HG_GL_TEST_PLATFORM}")
    else()
      add_test(NAME ${name} COMMAND ${name})
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    endif()
    # A QSKIP (no GL context) shows as skipped in ctest, not as passed; a failure still fails.
    set_tests_properties(${name} PROPERTIES LABELS widgets TIMEOUT 300
                         SKIP_REGULAR_EXPRESSION "Totals: [0-9]+ passed, 0 failed, [1-9]")
    # Recordings journal into $XDG_STATE_HOME/handguide/autosave: the build tree's, not the user's.
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT
                 "XDG_STATE_HOME=${CMAKE_CURRENT_BINARY_DIR}/test-state/${name}")
  endfunction()
  hg_widget_test(gui_options_test SOURCES "${PROJECT_SOURCE_DIR}/app/gui/gui_options.cpp")
  hg_widget_test(viewport_math_test)
  hg_widget_test(panels_test)
  hg_widget_test(layout_test)
  hg_widget_test(headset_server_test)
  hg_widget_test(trajectory_panel_test)
  hg_widget_test(live_motion_test)
  hg_widget_test(main_window_test DISPLAY)
  hg_widget_test(cell_test DISPLAY)
  # Against real peers (handguide-cli rsi-sim and headset-sim) with real-time loops: serial.
  hg_widget_test(connections_test)
  target_compile_definitions(connections_test PRIVATE HG_CLI_PATH="$<TARGET_FILE:handguide-cli>")
  target_link_libraries(connections_test PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(connections_test handguide-cli)
  set_tests_properties(connections_test PROPERTIES RUN_SERIAL TRUE)
  # The app in German when the locale says so, and no English left on screen.
  hg_widget_test(language_test)
  target_compile_definitions(language_test PRIVATE
                             HG_TS_FILE="${PROJECT_SOURCE_DIR}/translations/handguide_de.ts")
  set_property(TEST language_test APPEND PROPERTY ENVIRONMENT
               "LANG=de_DE.UTF-8;LC_ALL=;LC_MESSAGES=;LANGUAGE=")
  hg_widget_test(viewport_test DISPLAY)
  # A new user's path through the app, step by step; its screenshots go to $HG_WALKTHROUGH_SHOTS
  # (docs/make-screenshots points it at docs/images/), else to a temporary folder.
  hg_widget_test(walkthrough_test DISPLAY)
endif()
