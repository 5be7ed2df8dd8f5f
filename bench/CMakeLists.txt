
find_package(benchmark REQUIRED)

# The handshape library: check and contact solver.
add_executable(library_benchmark library_benchmark.cpp)
target_link_libraries(library_benchmark PRIVATE handshape::handshape handshape::contact_solver
                                                benchmark::benchmark)
handshape_set_warnings(library_benchmark)
