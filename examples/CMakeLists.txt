add_executable(hello_hand hello_hand.cpp)
target_link_libraries(hello_hand PRIVATE handshape::handshape)
handshape_set_warnings(hello_hand)
