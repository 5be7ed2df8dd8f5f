# libFuzzer targets, one per reader of untrusted input (docs/fuzzing.md).
# Built by the `fuzz` preset (clang, address + undefined sanitizers);
# scripts/fuzz.sh builds and runs them.
set(fuzz_targets handshape_json landmarks sequence bvh library lexicon_json lexicon_csv
    request_body notation pose_format holistic_json)
add_custom_target(fuzzers)
foreach(target ${fuzz_targets})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE handshape::handshape)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  handshape_set_warnings(fuzz_${target})
  add_dependencies(fuzzers fuzz_${target})
endforeach()
target_link_libraries(fuzz_lexicon_json PRIVATE handshape::lexicon)
target_link_libraries(fuzz_lexicon_csv PRIVATE handshape::lexicon)
target_link_libraries(fuzz_notation PRIVATE handshape::notation_text)
