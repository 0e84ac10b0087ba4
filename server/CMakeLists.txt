# handguide::server — the headset server's transport (Qt HTTP Server + Qt WebSockets, TLS through
# Qt's OpenSSL backend, certificates made with OpenSSL). The protocol itself lives in
# core/headset; handguide-cli and the desktop app both link this library. Qt WebSockets and Qt HTTP
# Server name the versionless Qt::Core in their link interfaces, so the versionless targets stay.
set(QT_NO_CREATE_VERSIONLESS_FUNCTIONS ON)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Network WebSockets HttpServer)
find_package(OpenSSL 3 REQUIRED)

add_library(handguide_server STATIC headset_server.cpp headset_server.hpp tls_identity.cpp
            tls_identity.hpp)
add_library(handguide::server ALIAS handguide_server)
set_target_properties(handguide_server PROPERTIES AUTOMOC ON OUTPUT_NAME handguide-server)
target_include_directories(handguide_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handguide_server PUBLIC handguide::core Qt6::Core Qt6::Network
                      Qt6::WebSockets Qt6::HttpServer PRIVATE OpenSSL::Crypto)
hg_set_warnings(handguide_server)
