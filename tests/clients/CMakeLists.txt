# Real-client checks of the exported files (tests/clients/README.md): the
# Khronos glTF-Validator and three.js (Node packages from package-lock.json,
# installed by scripts/setup_clients.sh) and Blender (Debian). A missing client
# is a failing test that says how to install it, never a silent skip.
option(HANDSHAPE_CLIENT_TESTS "Check the exports with real clients (glTF-Validator, three.js)" ON)
option(HANDSHAPE_BLENDER_TESTS "Also import the exports in Blender" ON)

add_executable(export_fixtures export_fixtures.cpp)
target_link_libraries(export_fixtures PRIVATE handshape::handshape)
handshape_set_warnings(export_fixtures)

if(NOT HANDSHAPE_CLIENT_TESTS)
  return()
endif()

set(fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(clients_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME clients.fixtures
  COMMAND sh ${clients_dir}/make_fixtures.sh $<TARGET_FILE:export_fixtures>
          $<TARGET_FILE:handshape_cli> ${PROJECT_SOURCE_DIR}/samples ${fixture_dir})
set_tests_properties(clients.fixtures PROPERTIES FIXTURES_SETUP client_files LABELS clients)

# handshape_client_test(name program args...): needs the fixture files.
function(handshape_client_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED client_files LABELS clients TIMEOUT 180)
endfunction()

find_program(HANDSHAPE_NODE node)
if(HANDSHAPE_NODE)
  set(run_node sh ${clients_dir}/run_node.sh ${HANDSHAPE_NODE} ${PROJECT_SOURCE_DIR})
  handshape_client_test(clients.gltf_validator ${run_node} ${clients_dir}/validate_gltf.mjs ${fixture_dir})
  handshape_client_test(clients.three ${run_node} ${clients_dir}/three_check.mjs ${fixture_dir})
else()
  foreach(t clients.gltf_validator clients.three)
    handshape_client_test(${t} sh -c "echo 'node not found: run scripts/setup_clients.sh' >&2 && exit 1")
  endforeach()
endif()

if(HANDSHAPE_BLENDER_TESTS)
  find_program(HANDSHAPE_BLENDER blender)
  if(HANDSHAPE_BLENDER)
    handshape_client_test(clients.blender ${HANDSHAPE_BLENDER} -b --factory-startup
      --python-exit-code 1 --python ${clients_dir}/blender_check.py -- ${fixture_dir})
  else()
    handshape_client_test(clients.blender sh -c
      "echo 'blender not found: run scripts/setup_clients.sh, or configure with -DHANDSHAPE_BLENDER_TESTS=OFF' >&2 && exit 1")
  endif()
endif()
