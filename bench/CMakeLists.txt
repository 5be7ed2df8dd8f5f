
add_subdirectory(render)  # skinning and rendering benchmarks (bench/render)
