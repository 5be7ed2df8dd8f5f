# The model as WebAssembly, for the studio page. A project of its own,
# configured with Emscripten's toolchain (the root CMakeLists.txt does it as an
# ExternalProject when em++ is installed; by hand:
#   emcmake cmake -S wasm -B build/wasm && cmake --build build/wasm).
# It compiles the model's own sources (core, model, controls, kinematics and
# the JSON formats), the same code as the CLI; a Node test compares the two.
cmake_minimum_required(VERSION 3.24)
project(handshape_wasm LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(HANDSHAPE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
include(${HANDSHAPE_ROOT}/cmake/Warnings.cmake)

# Header-only dependencies from the host (Debian packages). nlohmann/json
# lives in /usr/include, which must not be on the path (its C library headers
# would shadow Emscripten's), so it is reached through a link of its own.
set(HOST_EIGEN_DIR "/usr/include/eigen3" CACHE PATH "Eigen headers")
set(HOST_JSON_DIR "/usr/include/nlohmann" CACHE PATH "nlohmann/json headers")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/host-include)
file(CREATE_LINK ${HOST_JSON_DIR} ${CMAKE_BINARY_DIR}/host-include/nlohmann SYMBOLIC)

# Keep in step with the model part of src/CMakeLists.txt (a missing file
# fails to link; a changed one is caught by the Node comparison test).
set(model_sources
  core/assert.cpp core/file_io.cpp core/math.cpp
  model/hand_model.cpp
  controls/controls.cpp controls/orientation.cpp
  kinematics/forward_kinematics.cpp kinematics/landmarks_batch.cpp
  formats/handshape_json.cpp formats/json_read.cpp formats/json_text.cpp formats/pose_json.cpp
  library/collision.cpp)  # the capsule radii the page draws (partRadii)
list(TRANSFORM model_sources PREPEND ${HANDSHAPE_ROOT}/src/)

add_executable(handshape_model handshape_wasm.cpp ${model_sources})
target_include_directories(handshape_model PRIVATE ${HANDSHAPE_ROOT}/include)
target_include_directories(handshape_model SYSTEM PRIVATE ${HOST_EIGEN_DIR} ${CMAKE_BINARY_DIR}/host-include)
handshape_set_warnings(handshape_model)
target_compile_options(handshape_model PRIVATE -O2 -Wno-unknown-warning-option
  -include ${CMAKE_CURRENT_SOURCE_DIR}/compat.h)
# An ES module exporting a factory; memory may grow; the C ABI above plus
# malloc/free and the string and heap helpers the page uses.
target_link_options(handshape_model PRIVATE -O2
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createHandshapeModel -sENVIRONMENT=web,node
  -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0
  "-sEXPORTED_FUNCTIONS=_malloc,_free,_hs_control_count,_hs_body_count,_hs_landmark_count,_hs_model_json,_hs_look_json,_hs_pose,_hs_orient,_hs_last_error,_hs_orientation_from_json,_hs_orientation_to_json,_hs_mirror_orientation"
  "-sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8,HEAPF64")

# The notation panel's hs_notate (docs/notation.md, "In the studio"): notate
# and what it reads, the same sources as the native handshape_notation
# (without fromNotation, which needs Ceres). hs_notate is exported by
# EMSCRIPTEN_KEEPALIVE, so the export list above is untouched.
set(notation_sources
  notation/notate.cpp notation/symbols.cpp
  library/classification.cpp library/contacts.cpp)
list(TRANSFORM notation_sources PREPEND ${HANDSHAPE_ROOT}/src/)
target_sources(handshape_model PRIVATE ${notation_sources})
