# fabric::server — the HTTP API (Boost.Beast), auth, static web/, headless sessions; and the
# fabric-server program.
find_package(Boost 1.81 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
fabric_embed_text(${CMAKE_CURRENT_BINARY_DIR}/openapi_json.cc fabric::server openapi_json
                  ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
add_library(fabric_server
  src/api.cc
  src/api_context.cc
  src/api_fabrics.cc
  src/api_sessions.cc
  src/auth.cc
  src/headless_probe.cc
  src/headless_runner.cc
  src/http_server.cc
  src/job_pool.cc
  src/metrics.cc
  src/problem.cc
  src/request_target.cc
  src/response_cache.cc
  src/server_options.cc
  src/static_files.cc
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_json.cc)
add_library(fabric::server ALIAS fabric_server)
target_include_directories(fabric_server PUBLIC include PRIVATE src)
target_link_libraries(fabric_server
  PUBLIC fabric::catalog fabric::scene fabric::schemas Boost::headers Threads::Threads
  PRIVATE OpenSSL::Crypto fabric_warnings)

add_executable(fabric-server src/main.cc)
target_compile_definitions(fabric-server PRIVATE FABRIC_DEFAULT_WEB_ROOT="${PROJECT_SOURCE_DIR}/web")
target_link_libraries(fabric-server PRIVATE fabric::server fabric_warnings)
