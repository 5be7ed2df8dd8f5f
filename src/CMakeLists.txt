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
  library/asl_lex.cpp
  library/classification.cpp
  library/collision.cpp
  library/contacts.cpp
  library/distance.cpp
  library/handshape_library.cpp
  library/library_report.cpp
  library/library_entry.cpp
  library/validity.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_library_data.cpp
)
add_library(handshape::handshape ALIAS handshape)
target_include_directories(handshape PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(handshape PUBLIC cxx_std_20)
target_link_libraries(handshape PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
handshape_set_warnings(handshape)

# The built-in handshape library: data/handshapes/*.json embedded as text
# (cmake/EmbedTextFiles.cmake), so the tools need no data path. The list is
# explicit so that adding a file is a reviewed change; editing one re-embeds it.
set(HANDSHAPE_LIBRARY_DATA
  ${PROJECT_SOURCE_DIR}/data/handshapes/alphabet.json
  ${PROJECT_SOURCE_DIR}/data/handshapes/numbers.json
  ${PROJECT_SOURCE_DIR}/data/handshapes/phonological.json
)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_library_data.cpp
  COMMAND ${CMAKE_COMMAND}
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_library_data.cpp
    -DBASE_DIR=${PROJECT_SOURCE_DIR}
    "-DINPUTS=${HANDSHAPE_LIBRARY_DATA}"
    -P ${PROJECT_SOURCE_DIR}/cmake/EmbedTextFiles.cmake
  DEPENDS ${HANDSHAPE_LIBRARY_DATA} ${PROJECT_SOURCE_DIR}/cmake/EmbedTextFiles.cmake
  COMMENT "Embedding the handshape library data"
  VERBATIM)
target_include_directories(handshape PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/library)

# The contact solver (Ceres) is its own target, so the core library and what
# links only it (e.g. a WebAssembly build) do not need Ceres.
add_library(handshape_contact_solver library/contact_solver.cpp)
add_library(handshape::contact_solver ALIAS handshape_contact_solver)
target_link_libraries(handshape_contact_solver PUBLIC handshape::handshape PRIVATE Ceres::ceres)
handshape_set_warnings(handshape_contact_solver)

# landmarksBatch is compiled for several x86-64 levels (target_clones in the
# source); without contraction into FMA, every level gives the same floats.
set_source_files_properties(kinematics/landmarks_batch.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The lexicon (SQLite) and the transcription studio (HTTP server + page):
# targets of their own, so the model library and its WebAssembly build stay
# free of the database and the server.
add_subdirectory(lexicon)
if(HANDSHAPE_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
