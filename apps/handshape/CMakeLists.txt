add_executable(handshape_cli main.cpp commands.cpp pose_commands.cpp library_commands.cpp
                             export_commands.cpp render_commands.cpp fit_commands.cpp lexicon_commands.cpp
                             notation_commands.cpp spell_commands.cpp)
set_target_properties(handshape_cli PROPERTIES OUTPUT_NAME handshape)
target_link_libraries(handshape_cli PRIVATE handshape::handshape handshape::contact_solver
                                            handshape::render handshape::fitting
                                            handshape::lexicon handshape::notation
                                            CLI11::CLI11)
if(HANDSHAPE_BUILD_STUDIO)
  target_sources(handshape_cli PRIVATE studio_commands.cpp)
  target_link_libraries(handshape_cli PRIVATE handshape::studio)
endif()
handshape_set_warnings(handshape_cli)
