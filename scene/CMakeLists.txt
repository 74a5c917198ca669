# fabric::scene — the JSON edge of the solver: scene files and the material object.
add_library(fabric_scene src/material_json.cc src/scene_json.cc)
add_library(fabric::scene ALIAS fabric_scene)
target_include_directories(fabric_scene PUBLIC include)
target_link_libraries(fabric_scene PUBLIC fabric::sim fabric::schemas nlohmann_json::nlohmann_json
                      PRIVATE fabric_warnings)
