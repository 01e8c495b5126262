# The Assimp reader's logic, tested directly through its core library; Assimp's
# exporter writes the FBX, Collada and X twins of a glTF character.
rigcook_add_test(NAME assimp_reader_test SOURCES read_assimp_test.cpp
  LIBRARIES rigcook_assimp_reader_core rigcook_importer rigcook_procedural assimp::assimp Eigen3::Eigen)
