# Rig cloning (Luo, Huang, Chen and Liu): one algorithm per file under src/geometry.
add_library(rigcook_rig_clone_core STATIC
  src/landmarks.cpp
  src/geometry/cut_along_loops.cpp
  src/geometry/mesh_connectivity.cpp
  src/geometry/shortest_paths.cpp
  src/geometry/surface_topology.cpp
  src/geometry/weld_vertices.cpp)
target_include_directories(rigcook_rig_clone_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rigcook_rig_clone_core
  PUBLIC rigcook_plugin_sdk Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
rigcook_set_warnings(rigcook_rig_clone_core)
