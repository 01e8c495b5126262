rigcook_add_test(NAME gltf_reader_test SOURCES read_gltf_test.cpp
  LIBRARIES rigcook_gltf_reader_core nlohmann_json::nlohmann_json)
