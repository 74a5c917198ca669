# the closed forms of the validation cases, for fabric-bench and the sim tests
add_library(fabric_closed_forms closed_forms.cc)
target_include_directories(fabric_closed_forms PUBLIC .)
target_link_libraries(fabric_closed_forms PRIVATE fabric_warnings)

# fabric-bench: benchmarks of the solver (scaling, peers, accuracy, stability, trimming).
# The library holds everything but main() so the tests can check the writers and the harness.
add_library(fabric_bench_lib
  csv.cc
  heap_usage.cc
  mode_accuracy.cc
  mode_peers.cc
  mode_scaling.cc
  mode_solve.cc
  mode_stability.cc
  mode_trimming.cc
  mode_work.cc
  options.cc
  progress.cc
  report.cc
  scenes.cc
  stability.cc
  svg_plot.cc
  timed_run.cc)
target_include_directories(fabric_bench_lib PUBLIC .)
# mode_solve.cc solves the step's system again through sim's private system.h (sim/src)
target_include_directories(fabric_bench_lib PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_link_libraries(fabric_bench_lib PUBLIC fabric::sim fabric_sim_run fabric_closed_forms fabric_stability_cells
                      PRIVATE fabric_warnings)
add_executable(fabric-bench main.cc)
target_link_libraries(fabric-bench PRIVATE fabric_bench_lib fabric_warnings)
