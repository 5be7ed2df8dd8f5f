# Google Benchmark micro-benchmarks, one folder per module.
find_package(benchmark REQUIRED)
add_subdirectory(fitting)
