# What is particular to the Bullet backend (the common contracts: tests/backends/conformance*).
# Also Bullet itself: the tests reach the native handles (BulletBackend::world(), rigidBody()).
gale_add_test(bullet_backend_test SOURCES bullet_backend_test.cpp
  LIBS gale_test_support gale::bullet gale::core PkgConfig::GALE_BULLET)
# The redone step: a direct solve that ends non-finite is taken again with sequential impulses.
gale_add_test(bullet_fallback_test SOURCES bullet_fallback_test.cpp
  LIBS gale_test_support gale::bullet gale::core PkgConfig::GALE_BULLET)

# BulletAero (header-only glue) on game-made double-precision Bullet worlds, against BulletBackend
# through Simulation.
gale_add_test(bullet_aero_test SOURCES bullet_aero_test.cpp
  LIBS gale_test_support gale::bullet_glue gale::bullet gale::loaders gale::core
       PkgConfig::GALE_BULLET)
# The same glue in a program built against the single-precision Bullet (pkg-config `bullet`):
# gale::core, the glue and the tests' support (core only), never gale::bullet or the float64
# libraries beside it.
pkg_check_modules(GALE_TEST_BULLET_FLOAT REQUIRED IMPORTED_TARGET bullet)
gale_add_test(bullet_aero_float_test SOURCES bullet_aero_float_test.cpp
  LIBS gale_test_support gale::bullet_glue gale::core PkgConfig::GALE_TEST_BULLET_FLOAT)
