rigcook_add_test(NAME glb_writer_test SOURCES write_glb_test.cpp
  LIBRARIES rigcook_glb_writer_core draco::draco nlohmann_json::nlohmann_json)
rigcook_add_test(NAME glb_writer_compact_test SOURCES compact_clips_test.cpp
  LIBRARIES rigcook_glb_writer_core draco::draco nlohmann_json::nlohmann_json)
