# handshape_set_warnings(target): the project's warning set, errors when
# HANDSHAPE_WERROR is on (it is in every preset CI uses).
function(handshape_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  # GCC 12 false positives inside libstdc++ (GCC bugs 105329, 104336): off.
  # Clang (the asan and fuzz presets) has no such warning; under the sanitizers it
  # cannot vectorise the `omp simd` skinning loops and says so (-Wpass-failed).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(${target} PRIVATE -Wno-pass-failed)
  endif()
  if(HANDSHAPE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
