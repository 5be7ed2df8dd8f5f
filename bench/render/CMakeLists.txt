# Skinning throughput and offscreen render time (docs/rendering.md, "Speed").
find_package(benchmark REQUIRED)
add_executable(mesh_benchmark mesh_benchmark.cpp)
target_link_libraries(mesh_benchmark PRIVATE handshape::handshape benchmark::benchmark_main)
handshape_set_warnings(mesh_benchmark)
add_executable(render_benchmark render_benchmark.cpp)
target_link_libraries(render_benchmark PRIVATE handshape::render benchmark::benchmark_main)
handshape_set_warnings(render_benchmark)
