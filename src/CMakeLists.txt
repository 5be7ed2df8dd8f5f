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
)
add_library(handshape::handshape ALIAS handshape)
target_include_directories(handshape PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(handshape PUBLIC cxx_std_20)
target_link_libraries(handshape PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
handshape_set_warnings(handshape)

# The lexicon (SQLite) and the transcription studio (HTTP server + page):
# targets of their own, so the model library and its WebAssembly build stay
# free of the database and the server.
add_subdirectory(lexicon)
if(HANDSHAPE_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
