gale_add_test(render_test SOURCES render_test.cpp LIBS gale::render gale::core)
gale_add_test(force_samples_test SOURCES force_samples_test.cpp LIBS gale::render gale::core)
