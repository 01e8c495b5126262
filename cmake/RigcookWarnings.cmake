# rigcook_set_warnings(target): the project's warning set, applied to every target
# the project builds. Sanitizers come from RIGCOOK_SANITIZE and apply globally so
# that every library and plugin in the process is instrumented alike.

function(rigcook_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wcast-align -Wformat=2)
endfunction()

# Fuzzing instruments every library for coverage and with ASan/UBSan; only
# the fuzz targets link libFuzzer's main.
if(RIGCOOK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(RIGCOOK_SANITIZE)
  add_compile_options(-fsanitize=${RIGCOOK_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${RIGCOOK_SANITIZE})
endif()
