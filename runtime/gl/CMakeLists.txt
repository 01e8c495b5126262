# Drawing cooked characters: an OpenGL 3.3 core context (a GLFW window, or
# surfaceless EGL for headless rendering) and PNG images. Used by the crowd
# sample and by `rigcook preview`; links no part of the cooker.
find_package(glfw3 3.3 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
add_library(rigcook_runtime_gl STATIC src/gl_context.cpp src/gl_util.cpp src/png_image.cpp)
target_include_directories(rigcook_runtime_gl PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(rigcook_runtime_gl PUBLIC PkgConfig::EPOXY PRIVATE glfw PNG::PNG)
rigcook_set_warnings(rigcook_runtime_gl)
