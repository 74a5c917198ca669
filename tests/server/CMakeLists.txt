find_package(SQLite3 REQUIRED)
find_package(Boost 1.81 REQUIRED)
# the end-to-end tests start the real fabric-server binary
add_library(fabric_server_test_support STATIC server_process.cc)
target_compile_definitions(fabric_server_test_support PUBLIC FABRIC_SERVER_BINARY="$<TARGET_FILE:fabric-server>")
target_link_libraries(fabric_server_test_support PUBLIC Boost::headers GTest::gtest nlohmann_json::nlohmann_json
                      PRIVATE fabric_warnings)
add_dependencies(fabric_server_test_support fabric-server)

fabric_add_test(server_api_test SOURCES server_api_test.cc LIBS fabric_server_test_support fabric::schemas)
fabric_add_test(server_robustness_test SOURCES server_robustness_test.cc
                LIBS fabric_server_test_support SQLite::SQLite3)
fabric_add_test(server_units_test SOURCES api_route_test.cc request_target_test.cc static_files_test.cc job_pool_test.cc
                headless_probe_test.cc auth_test.cc LIBS fabric::server)
# the HTTP session on Beast's test::stream (a private header of server/)
fabric_add_test(server_http_session_test SOURCES http_session_test.cc LIBS fabric::server)
target_include_directories(server_http_session_test PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
# two fabric-server processes on one PostgreSQL catalogue (the test server of tests/CMakeLists.txt)
fabric_add_test(server_postgres_test SOURCES server_postgres_test.cc
                LIBS fabric_server_test_support fabric_postgres_test_support
                PROPERTIES ${FABRIC_POSTGRES_TEST_PROPERTIES})
