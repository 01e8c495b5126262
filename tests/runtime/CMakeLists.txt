# The runtime against the importer's reference evaluation of the same cooked
# files, the SIMD kernels against the scalar one, and every job's validation.
rigcook_add_test(NAME runtime_test
  SOURCES cooked_files.cpp character_test.cpp jobs_test.cpp skinning_test.cpp
  LIBRARIES TinyGLTF::TinyGLTF rigcook_runtime rigcook_importer rigcook_procedural)
