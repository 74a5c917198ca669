# fabric::sim — the cloth solver. Depends on Eigen (and CHOLMOD for the reference solver) only.
add_library(fabric_sim
  src/bending.cc
  src/contact.cc
  src/energy.cc
  src/energy_guard.cc
  src/forces.cc
  src/material.cc
  src/membrane.cc
  src/membrane_lanes.cc
  src/mesh.cc
  src/mesh_order.cc
  src/model.cc
  src/scene.cc
  src/state.cc
  src/step.cc
  src/system.cc
  src/paired_layout.cc
  src/pcg_paired.cc
  src/pcg_ssor.cc
  src/ssor_build.cc
  src/pcg_start.cc
  src/version.cc
  src/worker_pair.cc)
add_library(fabric::sim ALIAS fabric_sim)
target_include_directories(fabric_sim PUBLIC include ${CMAKE_BINARY_DIR}/generated PRIVATE src)
find_package(Threads REQUIRED)
target_link_libraries(fabric_sim PUBLIC fabric::common Eigen3::Eigen Threads::Threads PRIVATE fabric_warnings)
if(FABRIC_WITH_SUITESPARSE)
  target_sources(fabric_sim PRIVATE src/cholmod_solver.cc)
  target_include_directories(fabric_sim PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(fabric_sim PRIVATE ${CHOLMOD_LIBRARY})
endif()
# The membrane's eight-lane kernels (membrane_lanes8.h), where the target has AVX-512: only
# their file is built for it (the rest keeps -mno-avx512f, see the top CMakeLists.txt). The
# files of the membrane's loops then do each operation as written, with no multiply and add
# fused by the compiler: it fuses differently in code of different widths, and the four- and
# eight-lane kernels must agree to the bit (lane_kernels.h). (That costs the four-lane path,
# which valgrind runs, about 2 % more instructions a step.)
if(FABRIC_TARGET_AVX512)
  target_sources(fabric_sim PRIVATE src/membrane_lanes8.cc)
  set_source_files_properties(src/membrane_lanes8.cc PROPERTIES COMPILE_OPTIONS "-mavx512f;-ffp-contract=off")
  set_source_files_properties(src/membrane_lanes.cc src/forces.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
  target_compile_definitions(fabric_sim PRIVATE FABRIC_LANES8=1)
endif()
# packed.h passes 32-byte vectors between inline functions; built without AVX (FABRIC_ARCH
# x86-64), GCC warns that this would change an ABI that no function of it crosses
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(fabric_sim PRIVATE -Wno-psabi)
endif()
