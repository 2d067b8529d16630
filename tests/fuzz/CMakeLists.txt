# libFuzzer targets, in the ASan tree (the `asan` preset: clang, every library with ASan and
# UBSan, io/'s with libFuzzer's coverage). tests/fuzz/run.sh runs each for a bounded time
# from its seed corpus.
foreach(target fuzz_spec fuzz_data fuzz_show)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE attain_io attain_single_process)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
