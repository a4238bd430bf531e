# gale_library(<target> <export-name>)
#
# Gives an already created library target the properties every gale library shares, so each
# folder's CMakeLists.txt only lists its sources and its own dependencies:
#   - the alias gale::<export-name>, and EXPORT_NAME <export-name> so the installed and exported
#     target has the same name as the alias;
#   - C++20 as a usage requirement: the public headers use C++20 (std::span), so a consumer on an
#     older standard is raised to C++20 for the files that include them;
#   - the public include folder <folder>/include, from the source tree when building and from
#     <prefix>/include once installed;
#   - for compiled libraries, position-independent code (they may be linked into a shared object
#     such as a Python extension) and gale's warning and sanitizer flags, for the target's own
#     sources only: they are in no exported or installed interface;
#   - membership of the galeTargets export set (see GaleInstall.cmake).
# The include folder is ${CMAKE_CURRENT_SOURCE_DIR}/include of the calling CMakeLists.txt.
function(gale_library target export_name)
  add_library(gale::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})

  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    # Used by this target alone (LINK_LIBRARIES), never written to INTERFACE_LINK_LIBRARIES: a
    # PRIVATE target_link_libraries of a static library would add $<LINK_ONLY:gale_warnings> there,
    # which the build-tree export() keeps even inside $<BUILD_INTERFACE:...> (CMake < 3.26 has no
    # $<BUILD_LOCAL_INTERFACE:...>). gale's own programs link gale_warnings themselves.
    set_property(TARGET ${target} APPEND PROPERTY LINK_LIBRARIES gale_warnings)
  endif()
  target_compile_features(${target} ${scope} cxx_std_20)

  set(include_dir "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${include_dir}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

  set_property(GLOBAL APPEND PROPERTY GALE_EXPORTED_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY GALE_HEADER_DIRS "${include_dir}")
endfunction()
