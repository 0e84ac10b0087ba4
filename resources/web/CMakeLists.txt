# Bundles the web headset client (resources/web/src, plain ES modules) with esbuild from
# resources/web/node_modules (`npm ci`, run by packaging/install-deps) into HG_WEB_ROOT, which
# `handguide-cli serve --headset` and the app serve at `/`. No CDN at run time.
include(GNUInstallDirs)
if(NOT DEFINED HG_WEB_ROOT)
  set(HG_WEB_ROOT "${CMAKE_BINARY_DIR}/web")
endif()
find_program(HG_NODE node)
set(hg_web_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(HG_NODE AND EXISTS ${hg_web_dir}/node_modules/esbuild/package.json)
  file(GLOB hg_web_sources CONFIGURE_DEPENDS ${hg_web_dir}/src/*)
  add_custom_command(
    OUTPUT ${HG_WEB_ROOT}/index.html ${HG_WEB_ROOT}/app.js ${HG_WEB_ROOT}/style.css
    COMMAND ${HG_NODE} ${hg_web_dir}/build.mjs ${HG_WEB_ROOT}
    DEPENDS ${hg_web_sources} ${hg_web_dir}/build.mjs ${hg_web_dir}/package-lock.json
    COMMENT "Bundling the web headset client into ${HG_WEB_ROOT}"
    VERBATIM)
  add_custom_target(handguide_web ALL DEPENDS ${HG_WEB_ROOT}/index.html)
  # the bundle, its licence notes, no source map
  install(DIRECTORY ${HG_WEB_ROOT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handguide/web
          PATTERN "*.map" EXCLUDE)
else()
  message(STATUS "web client: not bundled (needs node and `npm ci` in ${hg_web_dir}; "
                 "packaging/install-deps does both)")
endif()

if(HG_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/web ${CMAKE_BINARY_DIR}/tests/web)
endif()
