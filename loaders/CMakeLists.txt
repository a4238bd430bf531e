add_library(gale_loaders
  src/scene_loader.cpp
  src/scene_writer.cpp
)
gale_library(gale_loaders loaders)
target_link_libraries(gale_loaders PUBLIC gale::core)
