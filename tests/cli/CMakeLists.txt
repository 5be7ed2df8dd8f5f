# CLI tests
if(TARGET handshape_cli)
  # `handshape render` and `handshape chart`, run as a user would.
  handshape_add_test(render_cli_test render_cli_test.cpp LIBS handshape::render)
  target_compile_definitions(render_cli_test PRIVATE
    HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
    HANDSHAPE_SHAPES_DIR="${PROJECT_SOURCE_DIR}/tests/data/shapes")
  add_dependencies(render_cli_test handshape_cli)
endif()
