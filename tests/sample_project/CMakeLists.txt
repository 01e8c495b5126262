# Tests of the sample project's procedural assets.
rigcook_add_test(NAME test_character_test
  SOURCES test_character_test.cpp
  LIBRARIES rigcook_procedural)

# The smooth procedural humanoid, its body variants and their ground truth.
rigcook_add_test(NAME humanoid_test
  SOURCES humanoid_test.cpp
  LIBRARIES rigcook_procedural)
