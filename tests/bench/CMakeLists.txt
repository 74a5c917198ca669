# fabric-bench: the CSV and SVG writers, the stability harness, and the program itself.
foreach(name csv options svg_plot stability timed_run)
  fabric_add_test(bench_${name}_test SOURCES ${name}_test.cc LIBS fabric_bench_lib)
  target_include_directories(bench_${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# the program: help for every mode, and the quick stability matrix runs and exits 0 (not 3:
# no non-finite number escaped)
add_test(NAME bench_cli_help COMMAND fabric-bench --help)
foreach(mode scaling peers accuracy stability trimming work solve)
  add_test(NAME bench_cli_help_${mode} COMMAND fabric-bench ${mode} --help)
endforeach()
add_test(NAME bench_cli_unknown_mode COMMAND fabric-bench no-such-mode)
set_tests_properties(bench_cli_unknown_mode PROPERTIES WILL_FAIL TRUE)
add_test(NAME bench_cli_stability_quick
         COMMAND fabric-bench stability --quick --no-progress --out ${CMAKE_CURRENT_BINARY_DIR}/stability-quick)
set_tests_properties(bench_cli_stability_quick PROPERTIES TIMEOUT 120)
# the same on the two-thread step: no non-finite number escapes there either (exit code 3)
add_test(NAME bench_cli_stability_quick_two_threads
         COMMAND fabric-bench stability --quick --threads 2 --no-progress
                 --out ${CMAKE_CURRENT_BINARY_DIR}/stability-quick-threads2)
set_tests_properties(bench_cli_stability_quick_two_threads PROPERTIES TIMEOUT 120)
# the solve probe runs on a small grid and reports an iteration cost
add_test(NAME bench_cli_solve_quick
         COMMAND fabric-bench solve --quick --size 12 --no-progress --out ${CMAKE_CURRENT_BINARY_DIR}/solve-quick)
set_tests_properties(bench_cli_solve_quick PROPERTIES PASS_REGULAR_EXPRESSION "iteration [0-9.]+ µs, fixed part")
# the accuracy mode's quick matrix runs with every error measured (it exits 1 on a NaN error)
add_test(NAME bench_cli_accuracy_quick
         COMMAND fabric-bench accuracy --quick --no-progress --out ${CMAKE_CURRENT_BINARY_DIR}/accuracy-quick)
set_tests_properties(bench_cli_accuracy_quick PROPERTIES TIMEOUT 300)
# bench/scene_variant.py --obj: the grid as an OBJ reproduces the grid's run, and numbered at
# random the same motion to the PCG tolerance
add_test(NAME bench_scene_variant_obj
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/obj_variant_check.py $<TARGET_FILE:fabric-sim>
                 ${PROJECT_SOURCE_DIR}/bench/scene_variant.py ${PROJECT_SOURCE_DIR}/examples/figure8-press.json
                 ${CMAKE_CURRENT_BINARY_DIR}/obj-variant)
