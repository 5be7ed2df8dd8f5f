handshape_add_test(render_test render_test.cpp LIBS handshape::render)
