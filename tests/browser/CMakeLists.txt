# Browser tests of the studio page in headless Chromium (playwright-core from
# package.json; Chromium from Debian). Label "browser": the asan preset leaves
# them out (they exercise the page, and the server is covered by studio_test).
find_program(HANDSHAPE_NODE node)
if(HANDSHAPE_NODE AND TARGET handshape_wasm AND EXISTS ${PROJECT_SOURCE_DIR}/node_modules/playwright-core
   AND EXISTS /usr/bin/chromium)
  add_test(NAME browser_studio
           COMMAND ${HANDSHAPE_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/studio.test.mjs)
  set_tests_properties(browser_studio PROPERTIES
    ENVIRONMENT "HANDSHAPE_CLI=$<TARGET_FILE:handshape_cli>"
    LABELS browser TIMEOUT 600 RUN_SERIAL TRUE)
  add_test(NAME browser_wrist
           COMMAND ${HANDSHAPE_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/wrist.test.mjs)
  set_tests_properties(browser_wrist PROPERTIES
    ENVIRONMENT "HANDSHAPE_CLI=$<TARGET_FILE:handshape_cli>"
    LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME browser_accounts
           COMMAND ${HANDSHAPE_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/accounts.test.mjs)
  set_tests_properties(browser_accounts PROPERTIES
    ENVIRONMENT "HANDSHAPE_CLI=$<TARGET_FILE:handshape_cli>"
    LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME browser_notation
           COMMAND ${HANDSHAPE_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/notation.test.mjs)
  set_tests_properties(browser_notation PROPERTIES
    ENVIRONMENT "HANDSHAPE_CLI=$<TARGET_FILE:handshape_cli>"
    LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(STATUS "browser tests skipped: need node, emscripten, npm ci (playwright-core) and chromium")
endif()

# docs/studio.md's "Fewer steps" table is what tests/browser/studio_steps.mjs
# measures on this build (node and the studio binary; no browser).
if(HANDSHAPE_NODE AND TARGET handshape_wasm AND EXISTS ${PROJECT_SOURCE_DIR}/node_modules/playwright-core)
  add_test(NAME docs.studio_steps
           COMMAND ${HANDSHAPE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/studio_steps.mjs
                   $<TARGET_FILE:handshape_cli> --check ${PROJECT_SOURCE_DIR}/docs/studio.md)
  set_tests_properties(docs.studio_steps PROPERTIES LABELS docs TIMEOUT 300)
endif()
