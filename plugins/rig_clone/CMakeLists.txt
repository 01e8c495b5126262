# Rig cloning (Luo, Huang, Chen and Liu): one algorithm per file under src/geometry.
add_library(rigcook_rig_clone_core STATIC
  src/assemble_rigged_scene.cpp
  src/character_surface.cpp
  src/clone_rig.cpp
  src/correspondence.cpp
  src/humanoid_landmarks.cpp
  src/landmarks.cpp
  src/pose_reference.cpp
  src/retarget_animation.cpp
  src/transfer_joints.cpp
  src/transfer_weights.cpp
  src/geometry/align_features.cpp
  src/geometry/closest_point.cpp
  src/geometry/conformal_map.cpp
  src/geometry/cut_along_loops.cpp
  src/geometry/envelope_surface.cpp
  src/geometry/fit_surface.cpp
  src/geometry/insert_surface_points.cpp
  src/geometry/landmark_warp.cpp
  src/geometry/locate_points.cpp
  src/geometry/mesh_connectivity.cpp
  src/geometry/ray_caster.cpp
  src/geometry/relax_foldovers.cpp
  src/geometry/shortest_paths.cpp
  src/geometry/simplify_surface.cpp
  src/geometry/stitch_boundaries.cpp
  src/geometry/subdivide_midpoints.cpp
  src/geometry/surface_closest_points.cpp
  src/geometry/surface_topology.cpp
  src/geometry/vertex_normals.cpp
  src/geometry/weld_vertices.cpp)
target_include_directories(rigcook_rig_clone_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rigcook_rig_clone_core
  PUBLIC rigcook_plugin_sdk Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE embree nanoflann::nanoflann meshoptimizer::meshoptimizer Threads::Threads)
rigcook_set_warnings(rigcook_rig_clone_core)

rigcook_add_plugin(NAME rig_clone
  KINDS processor
  SOURCES src/plugin_entry.cpp
  LIBRARIES rigcook_rig_clone_core
  DESCRIPTION "Clones a reference character's skeleton, skin weights and clips onto a static mesh")
