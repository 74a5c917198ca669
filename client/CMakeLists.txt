# fabric::client — the device link (UDP protocol, emulator), the 1 kHz haptic loop, virtual
# coupling, tactile rendering and the session recorder. Uses sim and scene; nothing of a server.

# the protocol and its filter depend on the standard library only: the fuzzer builds them alone
add_library(fabric_client_protocol src/protocol.cc src/packet_filter.cc)
add_library(fabric::client_protocol ALIAS fabric_client_protocol)
target_include_directories(fabric_client_protocol PUBLIC include)
target_link_libraries(fabric_client_protocol PRIVATE fabric_warnings)

add_library(fabric_client
  src/clock.cc
  src/coupling.cc
  src/device_emulator.cc
  src/force_guard.cc
  src/hand_script.cc
  src/haptic_loop.cc
  src/histogram.cc
  src/impairment.cc
  src/progress.cc
  src/recorder.cc
  src/tactile.cc
  src/udp_socket.cc)
add_library(fabric::client ALIAS fabric_client)
target_include_directories(fabric_client PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(fabric_client
  PUBLIC fabric::client_protocol fabric::sim fabric::scene fabric::common Eigen3::Eigen
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE fabric_warnings)

if(FABRIC_BUILD_TOOLS)
  add_executable(fabric-client tools/fabric_client_main.cc tools/cli.cc)
  target_link_libraries(fabric-client PRIVATE fabric::client fabric_warnings)
  add_executable(fabric-device-emulator tools/fabric_device_emulator_main.cc tools/cli.cc)
  target_link_libraries(fabric-device-emulator PRIVATE fabric::client fabric_warnings)
endif()

# libFuzzer target for the packet parser (clang only):
#   cmake -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFABRIC_BUILD_FUZZERS=ON
#   cmake --build build-fuzz --target fabric-protocol-fuzzer
#   build-fuzz/bin/fabric-protocol-fuzzer client/fuzz/corpus
if(FABRIC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FABRIC_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_executable(fabric-protocol-fuzzer fuzz/protocol_fuzzer.cc fuzz/fuzz_one.cc
                 src/protocol.cc src/packet_filter.cc)
  target_include_directories(fabric-protocol-fuzzer PRIVATE include fuzz)
  target_compile_options(fabric-protocol-fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fabric-protocol-fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
