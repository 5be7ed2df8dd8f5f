# The WebAssembly model against the native CLI, in Node.
find_program(HANDSHAPE_NODE node)
if(HANDSHAPE_NODE AND TARGET handshape_wasm)
  add_test(NAME wasm_matches_native
           COMMAND ${HANDSHAPE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/wasm_matches_native.mjs
                   $<TARGET_FILE:handshape_cli> ${CMAKE_BINARY_DIR}/wasm)
  set_tests_properties(wasm_matches_native PROPERTIES LABELS wasm TIMEOUT 120)
endif()
