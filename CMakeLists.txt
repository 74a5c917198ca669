cmake_minimum_required(VERSION 3.25)
project(fabrichand VERSION 0.1.0 LANGUAGES CXX)

# Options land in one generated config header (fabric/config.h).
option(FABRIC_BUILD_TESTS "Build the unit and integration tests" ON)
option(FABRIC_BUILD_TOOLS "Build the command-line programs (fabric-sim, ...)" ON)
option(FABRIC_WITH_SUITESPARSE "Build the CHOLMOD reference solver" ON)
option(FABRIC_BUILD_BENCH "Build fabric-bench (needs the tools)" ON)
option(FABRIC_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(FABRIC_BUILD_CLIENT "Build the haptic client, device link and emulator (client/)" ON)
option(FABRIC_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
# The instruction set to compile for (-march). The solver's packed kernels (sim/src/packed.h)
# are written for 4-wide double registers: with AVX (native on this workplace's EPYC, or
# x86-64-v3 for any x86 CPU since about 2015) the 32² step is about 1.3x faster than the
# x86-64 baseline build was; built for the baseline itself ("x86-64", no AVX), the step is
# about 1.2-1.7x slower than that build (bench/README.md). Empty: the compiler's default.
set(FABRIC_ARCH "native" CACHE STRING "-march value: native, x86-64-v3, x86-64, or empty for the compiler's default")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_library(fabric_warnings INTERFACE)
target_compile_options(fabric_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC bug 105329)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fabric_warnings INTERFACE -Wno-restrict)
endif()
if(FABRIC_WERROR)
  target_compile_options(fabric_warnings INTERFACE -Werror)
endif()
if(FABRIC_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${FABRIC_ARCH} FABRIC_ARCH_SUPPORTED)
  if(NOT FABRIC_ARCH_SUPPORTED)
    message(FATAL_ERROR "the compiler does not accept -march=${FABRIC_ARCH} (FABRIC_ARCH)")
  endif()
  # without AVX-512: the kernels use 256-bit registers, and Eigen's 512-bit paths make GCC 12
  # report false -Wmaybe-uninitialized warnings inside its own intrinsics header (the one file
  # built for AVX-512 all the same, the membrane's eight-lane kernels, uses no Eigen)
  add_compile_options(-march=${FABRIC_ARCH} -mno-avx512f)
  # whether that target has AVX-512 all the same: the membrane's eight-lane kernels use it
  # (sim/CMakeLists.txt)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=${FABRIC_ARCH}")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }"
                            FABRIC_TARGET_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
if(FABRIC_WITH_SUITESPARSE)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
endif()

configure_file(cmake/config.h.in ${CMAKE_BINARY_DIR}/generated/fabric/config.h)

include(cmake/FabricTest.cmake)
include(cmake/EmbedFile.cmake)

add_subdirectory(common)
add_subdirectory(schemas)
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(catalog)
add_subdirectory(server)
if(FABRIC_BUILD_CLIENT)
  add_subdirectory(client)
endif()
# fabric-bench's stability cells (bench/cells), which the sim tests run too: built with either,
# so that the sim tests do not need the bench
if(FABRIC_BUILD_TESTS OR (FABRIC_BUILD_TOOLS AND FABRIC_BUILD_BENCH))
  add_subdirectory(bench/cells)
endif()
if(FABRIC_BUILD_TOOLS)
  add_subdirectory(tools)
  # fabric-bench reuses fabric-sim's run library (fabric_sim_run)
  if(FABRIC_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
if(FABRIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
