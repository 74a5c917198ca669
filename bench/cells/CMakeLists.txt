# The stability cells: the scenes of fabric-bench's stability matrix and the energy measure they
# are judged by. A library of their own, on fabric::sim only, so that the sim tests that
# reproduce a cell run the bench's own definition and measure without linking the optional
# bench program library.
add_library(fabric_stability_cells energy_growth.cc stability_cells.cc)
target_include_directories(fabric_stability_cells PUBLIC .)
target_link_libraries(fabric_stability_cells PUBLIC fabric::sim PRIVATE fabric_warnings)
