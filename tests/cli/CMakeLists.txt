# CLI tests run the built `handshape` binary as a user would.
handshape_add_test(cli_test cli_test.cpp)
target_compile_definitions(cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(cli_test handshape_cli)

# The commented example must build and run.
add_test(NAME example.hello_hand COMMAND hello_hand)
set_tests_properties(example.hello_hand PROPERTIES PASS_REGULAR_EXPRESSION "clamped index.hook")
if(HANDSHAPE_BUILD_STUDIO)
  handshape_add_test(studio_cli_test studio_cli_test.cpp LIBS handshape::studio)
  target_compile_definitions(studio_cli_test PRIVATE HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>")
  add_dependencies(studio_cli_test handshape_cli)
endif()

# The handshape library's commands (docs/handshapes.md).
handshape_add_test(library_cli_test library_cli_test.cpp)
target_compile_definitions(library_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_LIBRARY_DATA_DIR="${PROJECT_SOURCE_DIR}/data/handshapes")
add_dependencies(library_cli_test handshape_cli)
