fabric_add_test(scene_json_test SOURCES scene_json_test.cc LIBS fabric::scene)
