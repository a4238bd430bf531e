add_library(gale_loaders
  src/body_blocks.cpp
  src/bounded_file.cpp
  src/diagnostics.cpp
  src/emitter.cpp
  src/joint_blocks.cpp
  src/lexer.cpp
  src/scene_loader.cpp
  src/scene_overrides.cpp
  src/scene_writer.cpp
  src/schema.cpp
  src/suggest.cpp
  src/values.cpp
  src/visual_mesh_keys.cpp
  src/wind_grid_reader.cpp
  src/world_blocks.cpp
)
gale_library(gale_loaders loaders)
target_link_libraries(gale_loaders PUBLIC gale::core)
