add_library(handshape
  core/assert.cpp
  core/file_io.cpp
  core/math.cpp
  model/hand_model.cpp
  controls/controls.cpp
  kinematics/forward_kinematics.cpp
  kinematics/landmarks_batch.cpp
  formats/handshape_json.cpp
  formats/pose_json.cpp
  formats/json_text.cpp
  formats/landmarks.cpp
  formats/handshape_sequence.cpp
  formats/bvh.cpp
  formats/gltf.cpp
  mesh/bone_box_mesh.cpp
  fitting/fitter.cpp
  fitting/nearest_handshape.cpp
)
add_library(handshape::handshape ALIAS handshape)
target_include_directories(handshape PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(handshape PUBLIC cxx_std_20)
target_link_libraries(handshape PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Ceres (Debian libceres-dev) is the fitter's solver; no public header includes it.
target_link_libraries(handshape PRIVATE Ceres::ceres)
handshape_set_warnings(handshape)

# glTF export (tinygltf; found in the top-level CMakeLists.txt).
target_include_directories(handshape SYSTEM PRIVATE ${HANDSHAPE_STB_INCLUDE_DIR})
target_link_libraries(handshape PRIVATE TinyGLTF::TinyGLTF)
