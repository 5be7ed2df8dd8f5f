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
    LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(STATUS "browser tests skipped: need node, emscripten, npm ci (playwright-core) and chromium")
endif()
