# the PostgreSQL tests' schema helper (catalog and server tests); libpq comes from catalog/
add_library(fabric_postgres_test_support STATIC support/postgres_test_schema.cc)
target_include_directories(fabric_postgres_test_support PUBLIC support)
target_link_libraries(fabric_postgres_test_support PUBLIC PkgConfig::LIBPQ PRIVATE fabric_warnings)
# a throwaway PostgreSQL server, started before the tests that need it and stopped after them
# (a ctest fixture); those tests take FABRIC_POSTGRES_TEST_PROPERTIES
set(FABRIC_TEST_POSTGRES_FILE ${CMAKE_CURRENT_BINARY_DIR}/postgres-test-server/conninfo)
add_test(NAME postgres_test_server_start
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/postgres_test_server.sh start ${FABRIC_TEST_POSTGRES_FILE})
add_test(NAME postgres_test_server_stop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/postgres_test_server.sh stop ${FABRIC_TEST_POSTGRES_FILE})
set_tests_properties(postgres_test_server_start PROPERTIES FIXTURES_SETUP postgres_server)
set_tests_properties(postgres_test_server_stop PROPERTIES FIXTURES_CLEANUP postgres_server)
set(FABRIC_POSTGRES_TEST_PROPERTIES FIXTURES_REQUIRED postgres_server
    ENVIRONMENT FABRIC_TEST_POSTGRES_FILE=${FABRIC_TEST_POSTGRES_FILE})
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(tools)
add_subdirectory(client)
add_subdirectory(catalog)
add_subdirectory(server)
if(FABRIC_BUILD_TOOLS AND FABRIC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
