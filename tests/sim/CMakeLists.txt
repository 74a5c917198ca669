# White-box tests may include sim's private headers (sim/src).
set(sim_test_libs fabric::sim)
foreach(name mesh membrane bending forces step energy catenary statics elastica allocation cholmod contact)
  fabric_add_test(sim_${name}_test SOURCES ${name}_test.cc LIBS ${sim_test_libs})
  target_include_directories(sim_${name}_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
target_sources(sim_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cc)
target_include_directories(sim_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
