# MediaPipe Hands on our renders (docs/mediapipe-check.md): node drives the
# handshape CLI and headless Chromium (Debian chromium; npm ci installs
# @mediapipe/hands and playwright-core from package.json). A few minutes on
# llvmpipe + SwiftShader. Not run in sanitizer builds: it exercises no new
# C++ beyond `handshape render`, which the render tests cover, and ASan makes
# it several times slower.
if(TARGET handshape_cli AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  find_program(NODE_EXECUTABLE node REQUIRED)
  add_test(NAME mediapipe_check
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mediapipe.mjs
      --cli $<TARGET_FILE:handshape_cli>
      --out ${CMAKE_CURRENT_BINARY_DIR}/images)
  set_tests_properties(mediapipe_check PROPERTIES LABELS mediapipe TIMEOUT 900)
endif()
