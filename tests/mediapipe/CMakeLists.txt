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
  # The fingerspelling round trip (docs/animation.md, "Round trip through
  # MediaPipe"): spell, render, MediaPipe, fit, read back, on the first 8
  # words of words.txt; about 2 minutes.
  add_test(NAME spell_round_trip
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/spell_round_trip.mjs
      --cli $<TARGET_FILE:handshape_cli>
      --out ${CMAKE_CURRENT_BINARY_DIR}/round_trip)
  set_tests_properties(spell_round_trip PROPERTIES LABELS mediapipe TIMEOUT 600)
endif()
