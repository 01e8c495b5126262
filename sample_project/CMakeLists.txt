# The sample project: procedural source assets generated in code (the repository
# holds code, not meshes).
add_subdirectory(procedural)
