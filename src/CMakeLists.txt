add_library(handshape
  core/assert.cpp
  core/file_io.cpp
  core/math.cpp
  model/hand_model.cpp
  controls/controls.cpp
  controls/orientation.cpp
  kinematics/forward_kinematics.cpp
  kinematics/landmarks_batch.cpp
  formats/handshape_json.cpp
  formats/pose_json.cpp
  formats/pose_format.cpp
  formats/holistic_json.cpp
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
  formats/json_text.cpp
  formats/json_read.cpp
  formats/landmarks.cpp
  formats/handshape_sequence.cpp
  formats/bvh.cpp
  formats/gltf.cpp
  mesh/bone_box_mesh.cpp
  mesh/decimate.cpp
  mesh/hand_field.cpp
  mesh/hand_mesh.cpp
  mesh/marching_tetrahedra.cpp
  mesh/mesh_checks.cpp
  skinning/skinning.cpp
  animation/transition_planner.cpp
  animation/fingerspelling.cpp
  animation/letter_movements.cpp
)
add_library(handshape::handshape ALIAS handshape)
target_include_directories(handshape PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(handshape PUBLIC cxx_std_20)
target_link_libraries(handshape PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# The mesh builder simplifies with meshoptimizer (Debian libmeshoptimizer-dev).
find_package(meshoptimizer REQUIRED)
target_link_libraries(handshape PRIVATE meshoptimizer::meshoptimizer)
# The skinning loops are vectorised with `omp simd` (no OpenMP runtime) and
# need sqrt/div without errno to vectorise.
set_source_files_properties(skinning/skinning.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno")

# The landmark fitter (Ceres, Debian libceres-dev) is its own target like the
# contact solver, so the core library and the WebAssembly build need no Ceres.
# No public header includes Ceres.
add_library(handshape_fitting fitting/fitter.cpp fitting/nearest_handshape.cpp fitting/arm.cpp
                              fitting/fit_json.cpp fitting/observations.cpp)
add_library(handshape::fitting ALIAS handshape_fitting)
target_link_libraries(handshape_fitting PUBLIC handshape::handshape PRIVATE Ceres::ceres)
handshape_set_warnings(handshape_fitting)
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

# The notations (docs/notation.md): pose -> HamNoSys / SiGML / ASL-LEX / SLPAA
# and back. It reads SiGML with pugixml (Debian libpugixml-dev) and meets the
# contacts a form implies with the contact solver.
# The symbols and the reader are a target of their own, without Ceres, for
# the fuzzer (fuzz/fuzz_notation.cpp).
find_package(pugixml REQUIRED)
add_library(handshape_notation_text notation/symbols.cpp notation/parse.cpp)
add_library(handshape::notation_text ALIAS handshape_notation_text)
target_link_libraries(handshape_notation_text PUBLIC handshape::handshape PRIVATE pugixml::pugixml)
handshape_set_warnings(handshape_notation_text)
add_library(handshape_notation notation/notate.cpp notation/from_notation.cpp)
add_library(handshape::notation ALIAS handshape_notation)
target_link_libraries(handshape_notation PUBLIC handshape::notation_text
                                                handshape::contact_solver)
handshape_set_warnings(handshape_notation)

# landmarksBatch is compiled for several x86-64 levels (target_clones in the
# source); without contraction into FMA, every level gives the same floats.
set_source_files_properties(kinematics/landmarks_batch.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# glTF export (tinygltf; found in the top-level CMakeLists.txt).
target_include_directories(handshape SYSTEM PRIVATE ${HANDSHAPE_STB_INCLUDE_DIR})
target_link_libraries(handshape PRIVATE TinyGLTF::TinyGLTF)
# Rendering: a separate library so that the model does not depend on OpenGL.
# EGL + libglvnd's libOpenGL (Debian libegl-dev, libopengl-dev; Mesa's
# libegl-mesa0 and libgl1-mesa-dri at run time), libpng for PNG files,
# FreeType for chart labels (libfreetype-dev, fonts-dejavu-core).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
add_library(handshape_render
  render/camera.cpp
  render/chart.cpp
  render/hand_renderer.cpp
  render/image.cpp
  render/renderer.cpp
  render/video.cpp
)
add_library(handshape::render ALIAS handshape_render)
target_link_libraries(handshape_render PUBLIC handshape PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG Freetype::Freetype)
# Video files (render/video.h): FFmpeg's libraries (Debian libavformat-dev,
# libavcodec-dev, libswscale-dev, libavutil-dev), private to video.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libswscale libavutil)
target_link_libraries(handshape_render PRIVATE PkgConfig::FFMPEG)
handshape_set_warnings(handshape_render)
# The lexicon (SQLite) and the transcription studio (HTTP server + page):
# targets of their own, so the model library and its WebAssembly build stay
# free of the database and the server.
add_subdirectory(lexicon)
if(HANDSHAPE_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
