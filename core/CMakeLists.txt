add_library(gale_core
  src/aero_model.cpp
  src/atomic_file.cpp
  src/backend.cpp
  src/scene.cpp
  src/shape.cpp
  src/flat_plate.cpp
  src/fluid.cpp
  src/numerical_fault.cpp
  src/simulation.cpp
  src/sphere.cpp
  src/stabilise.cpp
  src/trajectory.cpp
  src/wind_tunnel.cpp
  src/wind.cpp
)
add_library(gale::core ALIAS gale_core)
target_include_directories(gale_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gale_core PUBLIC Eigen3::Eigen PRIVATE gale_warnings)
