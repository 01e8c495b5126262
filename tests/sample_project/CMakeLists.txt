# Tests of the sample project's procedural assets.
rigcook_add_test(NAME test_character_test
  SOURCES test_character_test.cpp
  LIBRARIES rigcook_procedural)
