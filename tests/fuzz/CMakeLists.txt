# libFuzzer targets (GALE_FUZZ=ON, clang only); scripts/fuzz builds and runs them.
add_executable(scene_loader_fuzz scene_loader_fuzz.cpp)
target_link_libraries(scene_loader_fuzz PRIVATE gale::loaders gale::core gale_warnings)
target_link_options(scene_loader_fuzz PRIVATE -fsanitize=fuzzer)
