# Unit tests, mirrored by module (src/<module> -> tests/unit/<module>).
handshape_add_test(model_test model/hand_model_test.cpp)
handshape_add_test(controls_test controls/controls_test.cpp controls/orientation_test.cpp)
handshape_add_test(kinematics_test kinematics/forward_kinematics_test.cpp
                   kinematics/properties_test.cpp)
handshape_add_test(formats_test formats/handshape_json_test.cpp formats/pose_json_test.cpp
                   formats/json_text_test.cpp formats/json_read_test.cpp)
# kinematics: private helpers are tested through src/ includes.
handshape_add_test(sincos_test kinematics/sincos_test.cpp)
handshape_add_test(landmarks_batch_test kinematics/landmarks_batch_test.cpp)
target_include_directories(sincos_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_subdirectory(library)
add_subdirectory(formats)  # landmarks, sequences, BVH, glTF (tests/unit/formats/CMakeLists.txt)
add_subdirectory(mesh)
add_subdirectory(skinning)
add_subdirectory(render)
add_subdirectory(fitting)
add_subdirectory(notation)
add_subdirectory(animation)  # fingerspelling and its planner
# The lexicon's suite runs against both backends: PostgreSQL on the fixture's
# throw-away server (tests/postgres/).
handshape_add_test(lexicon_test lexicon/lexicon_test.cpp lexicon/lexicon_concurrency_test.cpp
                   lexicon/lexicon_exchange_test.cpp lexicon/lexicon_postgres_test.cpp
                   lexicon/lexicon_accounts_test.cpp lexicon/lexicon_notation_test.cpp
                   lexicon/lexicon_backends.cpp
                   LIBS handshape::lexicon handshape::notation SQLite::SQLite3 PkgConfig::LIBPQ
                   PROPERTIES FIXTURES_REQUIRED postgres)
target_include_directories(lexicon_test PRIVATE ${PROJECT_SOURCE_DIR}/src/lexicon)
target_compile_definitions(lexicon_test PRIVATE
  HANDSHAPE_TEST_POSTGRES_CONNINFO_FILE="${HANDSHAPE_TEST_POSTGRES_STATE}/conninfo")
if(HANDSHAPE_BUILD_STUDIO)
  handshape_add_test(studio_test studio/studio_server_test.cpp studio/studio_slow_clients_test.cpp
                     studio/studio_accounts_test.cpp
                     LIBS handshape::studio SQLite::SQLite3 PkgConfig::HTTPLIB)
  # Two studios on one PostgreSQL lexicon (the fixture's server).
  handshape_add_test(studio_postgres_test studio/studio_postgres_test.cpp
                     lexicon/lexicon_backends.cpp
                     LIBS handshape::studio SQLite::SQLite3 PkgConfig::HTTPLIB PkgConfig::LIBPQ
                     PROPERTIES FIXTURES_REQUIRED postgres)
  target_include_directories(studio_postgres_test PRIVATE ${PROJECT_SOURCE_DIR}/src/lexicon
                                                          ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(studio_postgres_test PRIVATE
    HANDSHAPE_TEST_POSTGRES_CONNINFO_FILE="${HANDSHAPE_TEST_POSTGRES_STATE}/conninfo")
endif()
