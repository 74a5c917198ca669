# The JSON Schemas are compiled into fabric::schemas so every program carries the exact
# documents it validates against (a fresh install needs no data files beside the binary), with
# the valijson-based Validator that server, client and tools share.
set(FABRIC_SCHEMA_FILES scene fabric session session-result problem)
set(embedded "")
foreach(name ${FABRIC_SCHEMA_FILES})
  string(REPLACE "-" "_" symbol ${name})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}_schema.cc)
  fabric_embed_text(${out} fabric::schemas ${symbol}_schema ${CMAKE_CURRENT_SOURCE_DIR}/${name}.schema.json)
  list(APPEND embedded ${out})
endforeach()
add_library(fabric_schemas src/validator.cc ${embedded})
add_library(fabric::schemas ALIAS fabric_schemas)
target_include_directories(fabric_schemas PUBLIC include)
target_link_libraries(fabric_schemas PUBLIC fabric::common nlohmann_json::nlohmann_json PRIVATE fabric_warnings)
