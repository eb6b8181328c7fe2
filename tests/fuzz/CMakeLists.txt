# libFuzzer targets (docs/fuzzing.md). Configured only with -DPGOLOG_FUZZ=ON
# and clang, in a build directory of their own (scripts/fuzz.sh: build-fuzz/).
foreach(t fuzz_check fuzz_project fuzz_env_line fuzz_repl_input)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE pgolog_core)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
