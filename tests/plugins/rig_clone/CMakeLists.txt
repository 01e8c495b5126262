rigcook_add_test(NAME rig_clone_test
  SOURCES landmarks_test.cpp surface_test.cpp clone_rig_test.cpp
  LIBRARIES rigcook_rig_clone_core rigcook_importer)
