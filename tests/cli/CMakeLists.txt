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
  handshape_add_test(studio_cli_test studio_cli_test.cpp LIBS handshape::studio PkgConfig::HTTPLIB)
  target_compile_definitions(studio_cli_test PRIVATE HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>")
  add_dependencies(studio_cli_test handshape_cli)
endif()

# `handshape lexicon copy`, between SQLite files and the PostgreSQL test server.
handshape_add_test(lexicon_cli_test lexicon_cli_test.cpp
                   ${PROJECT_SOURCE_DIR}/tests/unit/lexicon/lexicon_backends.cpp
                   LIBS handshape::lexicon handshape::notation SQLite::SQLite3 PkgConfig::LIBPQ
                   PROPERTIES FIXTURES_REQUIRED postgres)
target_include_directories(lexicon_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/src/lexicon
                                                    ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(lexicon_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_TEST_POSTGRES_CONNINFO_FILE="${HANDSHAPE_TEST_POSTGRES_STATE}/conninfo")
add_dependencies(lexicon_cli_test handshape_cli)

# The handshape library's commands (docs/handshapes.md).
handshape_add_test(library_cli_test library_cli_test.cpp)
target_compile_definitions(library_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_LIBRARY_DATA_DIR="${PROJECT_SOURCE_DIR}/data/handshapes")
add_dependencies(library_cli_test handshape_cli)
# `handshape export` (apps/handshape/export_commands.cpp).
handshape_add_test(export_cli_test export_cli_test.cpp)
target_compile_definitions(export_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(export_cli_test handshape_cli)
# CLI tests
if(TARGET handshape_cli)
  # `handshape render` and `handshape chart`, run as a user would.
  handshape_add_test(render_cli_test render_cli_test.cpp LIBS handshape::render)
  target_compile_definitions(render_cli_test PRIVATE
    HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
    HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
  add_dependencies(render_cli_test handshape_cli)
endif()

# `handshape fit` (apps/handshape/fit_commands.cpp).
handshape_add_test(fit_cli_test fit_cli_test.cpp)
target_compile_definitions(fit_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SOURCE="${PROJECT_SOURCE_DIR}"
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}")  # set in tests/unit/formats
add_dependencies(fit_cli_test handshape_cli)

# Hostile and degenerate input to every command (issue 19).
handshape_add_test(hardening_cli_test hardening_cli_test.cpp)
target_compile_definitions(hardening_cli_test PRIVATE
  HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>"
  HANDSHAPE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(hardening_cli_test handshape_cli)
# `handshape notate` and `handshape from-notation` (docs/notation.md).
handshape_add_test(notation_cli_test notation_cli_test.cpp)
target_compile_definitions(notation_cli_test PRIVATE HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>")
add_dependencies(notation_cli_test handshape_cli)
# `handshape spell` (apps/handshape/spell_commands.cpp).
handshape_add_test(spell_cli_test spell_cli_test.cpp)
target_compile_definitions(spell_cli_test PRIVATE HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>")
add_dependencies(spell_cli_test handshape_cli)
# `handshape render --sequence` to MP4, GIF and PNG frames, decoded back.
handshape_add_test(video_cli_test video_cli_test.cpp LIBS handshape::render)
target_compile_definitions(video_cli_test PRIVATE HANDSHAPE_CLI="$<TARGET_FILE:handshape_cli>")
add_dependencies(video_cli_test handshape_cli)
