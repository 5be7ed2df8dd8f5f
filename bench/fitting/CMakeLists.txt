# Per-frame fit time, cold and warm-started (docs/performance.md, "Fitting").
add_executable(fitting_benchmark fitting_benchmark.cpp)
target_link_libraries(fitting_benchmark PRIVATE handshape::fitting benchmark::benchmark)
# Shares the synthetic hands of the fitter's tests.
target_include_directories(fitting_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/fitting
                                                    ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fitting_benchmark PRIVATE HANDSHAPE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}")  # the real recording; set in tests/unit/formats
handshape_set_warnings(fitting_benchmark)
