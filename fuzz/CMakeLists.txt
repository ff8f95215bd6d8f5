# libFuzzer targets (FRUSTRA_FUZZ=ON, clang). The whole build then carries
# -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists).
function(frustra_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE frustra::internal)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

frustra_fuzz_target(fuzz_loader)
frustra_fuzz_target(fuzz_splitter)
frustra_fuzz_target(fuzz_light_pass)
