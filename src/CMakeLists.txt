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
  mesh/decimate.cpp
  mesh/hand_field.cpp
  mesh/hand_mesh.cpp
  mesh/marching_tetrahedra.cpp
  mesh/mesh_checks.cpp
  skinning/skinning.cpp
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
handshape_set_warnings(handshape)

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
)
add_library(handshape::render ALIAS handshape_render)
target_link_libraries(handshape_render PUBLIC handshape PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG Freetype::Freetype)
handshape_set_warnings(handshape_render)
