# What the tests share: a fake in-memory engine, builders of scene bodies, and the reference
# solutions (reference.h) that the tests and the validation report compare gale against.
add_library(gale_test_support STATIC fake_backend.cpp scene_builders.cpp reference.cpp)
target_include_directories(gale_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gale_test_support PUBLIC gale::core PRIVATE gale_warnings)
# A replacement global operator new that counts allocations (allocation_counter.h). An object
# library, so the replacement is always linked in; only into test programs of their own.
add_library(gale_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(gale_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gale_allocation_counter PRIVATE gale_warnings)

gale_add_test(test_support_test SOURCES fake_backend_test.cpp reference_test.cpp
              LIBS gale_test_support gale::core)
