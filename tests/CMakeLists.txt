include(GoogleTest)

# gale_add_test(NAME SOURCES... LIBS libs...)
function(gale_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main gale_warnings)
  target_compile_definitions(${name} PRIVATE
    GALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GALE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # tests/support/sanitized.h: smaller workloads under the sanitizers, by its rule.
  if(GALE_SANITIZE)
    target_compile_definitions(${name} PRIVATE GALE_SANITIZED)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(loaders)
add_subdirectory(backends)
if(GALE_WITH_RENDER)
  add_subdirectory(render)
endif()
# The CLI tests run the gale program.
if(GALE_BUILD_CLI)
  add_subdirectory(cli)
endif()
add_subdirectory(run)
add_subdirectory(validation)
