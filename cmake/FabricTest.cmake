# fabric_add_test(NAME SOURCES... LIBS ... [PREFIX P] [PROPERTIES ...]): one GoogleTest
# executable registered with ctest, a ctest test per GoogleTest test (named P + Suite.Test),
# each with PROPERTIES besides the common timeout.
find_package(GTest QUIET)
function(fabric_add_test name)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main fabric_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${ARG_PREFIX}" PROPERTIES TIMEOUT 600 ${ARG_PROPERTIES})
endfunction()
if(GTest_FOUND)
  include(GoogleTest)
endif()
