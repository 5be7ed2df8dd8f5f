# Tests of the file formats (src/formats).

# The real recorded landmarks (../shared/external/tfjs-asl-hand, read-only).
# The repository sits beside `shared/` in the main checkout and two levels
# below it in a worktree; CI may point elsewhere with -DHANDSHAPE_EXTERNAL_DIR.
if(NOT HANDSHAPE_EXTERNAL_DIR)
  foreach(candidate ${PROJECT_SOURCE_DIR}/../shared/external ${PROJECT_SOURCE_DIR}/../../shared/external)
    if(EXISTS ${candidate}/tfjs-asl-hand/asl_hand_3d.full.json)
      get_filename_component(HANDSHAPE_EXTERNAL_DIR ${candidate} ABSOLUTE)
      break()
    endif()
  endforeach()
endif()
set(HANDSHAPE_EXTERNAL_DIR "${HANDSHAPE_EXTERNAL_DIR}" CACHE PATH
    "Folder holding the shared real recordings (tfjs-asl-hand/...)")

handshape_add_test(landmarks_test landmarks_test.cpp)
target_compile_definitions(landmarks_test PRIVATE
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}")
handshape_add_test(handshape_sequence_test handshape_sequence_test.cpp)
handshape_add_test(bvh_test bvh_test.cpp)
# Reads the written files back with tinygltf (its loader, not our writer).
handshape_add_test(gltf_test gltf_test.cpp LIBS TinyGLTF::TinyGLTF)
target_include_directories(gltf_test SYSTEM PRIVATE ${HANDSHAPE_STB_INCLUDE_DIR})
# The shared pose-format recordings (../shared/external/pose-format): skipped
# with a message when absent.
handshape_add_test(pose_format_test pose_format_test.cpp)
target_compile_definitions(pose_format_test PRIVATE
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}"
  HANDSHAPE_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")
# MediaPipe Holistic JSON: tests/data/holistic/ made from the shared
# pose-format recording, fitted as the .pose file is (hence the fitter).
handshape_add_test(holistic_json_test holistic_json_test.cpp LIBS handshape::fitting)
target_compile_definitions(holistic_json_test PRIVATE
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}"
  HANDSHAPE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
