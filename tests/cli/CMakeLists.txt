# CLI tests run the built `handshape` binary as a user would.
handshape_add_test(cli_test cli_test.cpp)
target_compile_definitions(cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(cli_test handshape_cli)

# `handshape export` (apps/handshape/export_commands.cpp).
handshape_add_test(export_cli_test export_cli_test.cpp)
target_compile_definitions(export_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(export_cli_test handshape_cli)

# `handshape fit` (apps/handshape/fit_commands.cpp).
handshape_add_test(fit_cli_test fit_cli_test.cpp)
target_compile_definitions(fit_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SOURCE="${PROJECT_SOURCE_DIR}"
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}")  # set in tests/unit/formats
add_dependencies(fit_cli_test handshape_cli)
