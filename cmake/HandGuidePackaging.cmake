# CPack: a Debian package of the CLI, the app, the core library and the bundled resources.
include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handguide
        PATTERN "*.py" EXCLUDE PATTERN "web" EXCLUDE) # the web client installs its bundle
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "handguide")
set(CPACK_PACKAGE_CONTACT "HandGuide developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
