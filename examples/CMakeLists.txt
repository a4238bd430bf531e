# Programs that use an installed gale the way a game would: find_package(gale), nothing from gale's
# source tree. Configure against an install prefix:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<gale prefix>
# scripts/examples installs gale into a temporary prefix, builds these, runs them and compares
# their trajectories with `gale run` of the equivalent scenes in scenes/.
cmake_minimum_required(VERSION 3.22)
project(gale_examples CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
endif()

find_package(gale REQUIRED)
# The game brings its own engines: gale's glue links neither.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# The game's own ODE world; aerodynamics through gale::OdeAero.
add_executable(ode_world ode_world.cpp)
target_link_libraries(ode_world PRIVATE gale::ode_glue PkgConfig::ODE)

# The game's own double-precision Bullet world, substepped; aerodynamics through gale::BulletAero.
add_executable(bullet_world bullet_world.cpp)
target_link_libraries(bullet_world PRIVATE gale::bullet_glue PkgConfig::BULLET)

# gale as the framework: a scene file, a backend by name, gale::Simulation in a game loop that
# adds and removes a body and changes the wind, and one frame rendered off-screen.
find_package(gale REQUIRED COMPONENTS render)
add_executable(framework framework.cpp)
target_link_libraries(framework PRIVATE gale::backends gale::loaders gale::render gale::core)
