# One libFuzzer binary per reader; scripts/fuzz.sh builds and runs them.
foreach(name fuzz_config fuzz_agent fuzz_wad)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tpg_lib)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
