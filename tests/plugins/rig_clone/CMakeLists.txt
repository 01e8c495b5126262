rigcook_add_test(NAME rig_clone_test
  SOURCES landmarks_test.cpp humanoid_landmarks_test.cpp surface_test.cpp clone_rig_test.cpp messy_inputs_test.cpp pose_reference_test.cpp
  LIBRARIES rigcook_rig_clone_core rigcook_importer rigcook_procedural)

# One target per geometry algorithm, as the sources are laid out.
rigcook_add_test(NAME rig_clone_geometry_test
  SOURCES conformal_map_test.cpp relax_foldovers_test.cpp locate_points_test.cpp align_features_test.cpp subdivide_midpoints_test.cpp
    closest_point_test.cpp insert_surface_points_test.cpp landmark_warp_test.cpp guided_costs_test.cpp
    stitch_boundaries_test.cpp fit_surface_test.cpp envelope_surface_test.cpp simplify_surface_test.cpp
  LIBRARIES rigcook_rig_clone_core)
