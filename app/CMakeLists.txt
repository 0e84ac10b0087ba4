
# handguide-cli: the headless tool and server (scripts and acceptance checks use it).
file(GLOB HG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_executable(handguide-cli ${HG_CLI_SOURCES})
target_link_libraries(handguide-cli PRIVATE handguide::core nlohmann_json::nlohmann_json)
target_compile_definitions(handguide-cli PRIVATE HG_RESOURCE_DIR="${HG_RESOURCE_DIR}"
                           HG_INSTALLED_RESOURCE_DIR="${CMAKE_INSTALL_PREFIX}/share/handguide")
hg_set_warnings(handguide-cli)
install(TARGETS handguide-cli RUNTIME DESTINATION bin)
