# Client tests: protocol, parser corpus, coupling, tactile, guard, loop (fake link), allocation,
# loopback end to end. None asserts a time.
set(client_test_defs FABRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fabric_add_test(client_protocol_test SOURCES protocol_test.cc LIBS fabric::client_protocol)

fabric_add_test(client_fuzz_corpus_test
  SOURCES fuzz_corpus_test.cc ${PROJECT_SOURCE_DIR}/client/fuzz/fuzz_one.cc
  LIBS fabric::client_protocol)
target_include_directories(client_fuzz_corpus_test PRIVATE ${PROJECT_SOURCE_DIR}/client/fuzz)
target_compile_definitions(client_fuzz_corpus_test PRIVATE
  FABRIC_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/client/fuzz/corpus")

fabric_add_test(client_units_test
  SOURCES coupling_test.cc tactile_test.cc force_guard_test.cc support_test.cc progress_test.cc
  LIBS fabric::client)

fabric_add_test(client_haptic_loop_test SOURCES haptic_loop_test.cc impairment_test.cc LIBS fabric::client)
target_compile_definitions(client_haptic_loop_test PRIVATE ${client_test_defs})

fabric_add_test(client_no_allocation_test SOURCES no_allocation_test.cc ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cc LIBS fabric::client)
target_include_directories(client_no_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(client_no_allocation_test PRIVATE ${client_test_defs})
# GCC sees the replaced operator new's malloc paired with the replaced delete's free inside
# inlined library code and warns (a false positive: both sides are replaced together)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(client_no_allocation_test PRIVATE -Wno-mismatched-new-delete)
endif()

fabric_add_test(client_loopback_test SOURCES loopback_test.cc LIBS fabric::client)
target_compile_definitions(client_loopback_test PRIVATE ${client_test_defs})

# the programs as a user runs them (help, bad input, a 2 s session between two processes)
if(FABRIC_BUILD_TOOLS)
  add_test(NAME client_cli_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE_DIR:fabric-client> ${PROJECT_SOURCE_DIR})
  set_tests_properties(client_cli_test PROPERTIES TIMEOUT 120)
endif()

fabric_add_test(client_contact_loop_test SOURCES contact_loop_test.cc LIBS fabric::client)
target_compile_definitions(client_contact_loop_test PRIVATE ${client_test_defs})
