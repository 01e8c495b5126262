# Tests of the sample project's procedural assets.
rigcook_add_test(NAME test_character_test
  SOURCES test_character_test.cpp
  LIBRARIES rigcook_procedural)

# The smooth procedural humanoid, its body variants and their ground truth.
rigcook_add_test(NAME humanoid_test
  SOURCES humanoid_test.cpp
  LIBRARIES rigcook_procedural)

# The crowd sample rendered headless: frames on disk, characters covering a
# sensible part of the image, pixels changing between frames.
if(TARGET rigcook-crowd)
  find_package(PNG REQUIRED)
  rigcook_add_test(NAME crowd_test
    SOURCES crowd_test.cpp
    LIBRARIES PNG::PNG)
  add_dependencies(crowd_test rigcook-crowd)
  target_compile_definitions(crowd_test PRIVATE RIGCOOK_CROWD="$<TARGET_FILE:rigcook-crowd>")
endif()
