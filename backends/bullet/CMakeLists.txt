# gale::bullet_glue: header-only glue for programs that drive their own Bullet world. It shares the
# include folder with the adapter (gale/bullet/...), links gale::core only and never Bullet itself:
# the program brings its own Bullet, possibly the single-precision build. Drop its headers into
# include/gale/bullet/; nothing to add here.
add_library(gale_bullet_glue INTERFACE)
gale_library(gale_bullet_glue bullet_glue)
target_link_libraries(gale_bullet_glue INTERFACE gale::core)

# gale::bullet: the Backend adapter over the double-precision Bullet build.
if(GALE_WITH_BULLET)
  add_library(gale_bullet bullet_backend.cpp)
  gale_library(gale_bullet bullet)
  # Bullet's headers are system headers: their own warnings are not ours.
  target_include_directories(gale_bullet SYSTEM PRIVATE ${GALE_BULLET_INCLUDE_DIRS})
  target_link_libraries(gale_bullet PUBLIC gale::core PRIVATE PkgConfig::GALE_BULLET)
endif()
