# The studio server, with the page's files built into it (docs/studio.md).
find_package(PkgConfig REQUIRED)
# Debian builds cpp-httplib as a shared library (with OpenSSL, zlib and
# brotli support); its .pc file carries the matching defines and link flags.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# ---- the WebAssembly model (wasm/, built with Emscripten) -------------------
find_program(HANDSHAPE_EMCMAKE emcmake)
set(wasm_dir ${CMAKE_BINARY_DIR}/wasm)
set(wasm_files "")
if(HANDSHAPE_BUILD_WASM AND HANDSHAPE_EMCMAKE)
  include(ExternalProject)
  # Debian's emscripten needs its node modules (acorn) on NODE_PATH.
  set(em_env ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
  ExternalProject_Add(handshape_wasm
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/wasm
    BINARY_DIR ${wasm_dir}
    CONFIGURE_COMMAND ${em_env} ${HANDSHAPE_EMCMAKE} ${CMAKE_COMMAND} -S <SOURCE_DIR>
                      -B <BINARY_DIR> -G Ninja -DCMAKE_BUILD_TYPE=Release
    BUILD_COMMAND ${em_env} ${CMAKE_COMMAND} --build <BINARY_DIR>
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON  # the inner build decides what is out of date (src/ edits)
    BUILD_BYPRODUCTS ${wasm_dir}/handshape_model.js ${wasm_dir}/handshape_model.wasm)
  set(wasm_files /wasm/handshape_model.js ${wasm_dir}/handshape_model.js
                 /wasm/handshape_model.wasm ${wasm_dir}/handshape_model.wasm)
  set(HANDSHAPE_WASM_DIR ${wasm_dir} PARENT_SCOPE)
else()
  message(WARNING "emcmake not found (apt-get install emscripten): the studio page will have "
                  "no model. scripts/setup.sh installs it.")
endif()

# ---- the page, three.js ------------------------------------------------------
set(web_dir ${PROJECT_SOURCE_DIR}/apps/studio-web)
file(GLOB page_files CONFIGURE_DEPENDS ${web_dir}/*.html ${web_dir}/*.js ${web_dir}/*.css)
set(entries "")
foreach(f ${page_files})
  get_filename_component(n ${f} NAME)
  list(APPEND entries /${n} ${f})
endforeach()
set(three ${PROJECT_SOURCE_DIR}/node_modules/three)
if(EXISTS ${three}/build/three.module.js)
  list(APPEND entries
    /vendor/three/three.module.js ${three}/build/three.module.js
    /vendor/three/three.core.js ${three}/build/three.core.js
    /vendor/three/addons/controls/OrbitControls.js ${three}/examples/jsm/controls/OrbitControls.js
    /vendor/three/addons/loaders/GLTFLoader.js ${three}/examples/jsm/loaders/GLTFLoader.js
    /vendor/three/addons/utils/BufferGeometryUtils.js ${three}/examples/jsm/utils/BufferGeometryUtils.js
    /vendor/three/addons/utils/SkeletonUtils.js ${three}/examples/jsm/utils/SkeletonUtils.js
    /vendor/three/LICENSE ${three}/LICENSE)
else()
  message(WARNING "node_modules/three is missing (run npm ci): the studio page will not load")
endif()
list(APPEND entries ${wasm_files})
include(EmbedFiles)
handshape_embed_files(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
                      FUNCTION embeddedWebAssets ENTRIES ${entries})

add_library(handshape_studio studio_server.cpp accounts.cpp guarded_http.cpp web_mime.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_library(handshape::studio ALIAS handshape_studio)
target_link_libraries(handshape_studio PUBLIC handshape::lexicon PRIVATE PkgConfig::HTTPLIB)
handshape_set_warnings(handshape_studio)
if(TARGET handshape_wasm)
  add_dependencies(handshape_studio handshape_wasm)
endif()
