# The web headset client's Chromium tests (label `web`): headless Debian chromium, IWER emulating
# a Meta Quest 3 with hands. A machine without node, Chromium, the npm modules or the bundle
# reports them skipped (77) with the reason, never passed.
set(hg_web_env "HG_WEB_DIST=${HG_WEB_ROOT}")
if(HG_NODE)
  set(hg_web_run ${HG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/run.mjs)
else()
  set(hg_web_run sh -c "echo 'SKIP: no node on this machine (packaging/install-deps installs it)'; exit 77" --)
endif()
# The page's pure parts (pinch hysteresis, HGM1, token fragment, poses): node only.
if(HG_NODE)
  add_test(NAME web_unit COMMAND ${HG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/run.mjs --unit)
  set_tests_properties(web_unit PROPERTIES LABELS web SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()
# Against the mock protocol-v1 server in this folder (pairing, refusals, upload, registration).
add_test(NAME web_mock COMMAND ${hg_web_run} --server mock)
set_tests_properties(web_mock PROPERTIES LABELS web SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                     ENVIRONMENT "${hg_web_env}" TIMEOUT 600)
# Against the real `handguide-cli serve --headset` (sim robot), where the tree has the server.
if(TARGET handguide-cli AND EXISTS ${PROJECT_SOURCE_DIR}/server/headset_server.cpp)
  add_test(NAME web_server COMMAND ${hg_web_run} --server real)
  set_tests_properties(web_server PROPERTIES LABELS web SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       ENVIRONMENT "${hg_web_env};HG_CLI=$<TARGET_FILE:handguide-cli>" TIMEOUT 600)
endif()
