# Benchmarks (Google Benchmark); not part of ctest. Run them on an idle machine, see docs/benchmarks.md.
set(TPG_BENCHMARKS bench_memory bench_interpreter bench_decision bench_generation bench_training bench_bipedal bench_vizdoom bench_vizdoom_env)
foreach(name IN LISTS TPG_BENCHMARKS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tpg_lib benchmark::benchmark)
endforeach()

# A fixed workload without Google Benchmark, for instruction counts under callgrind (bench/callgrind.sh).
add_executable(callgrind_workload callgrind_workload.cpp)
target_link_libraries(callgrind_workload PRIVATE tpg_lib)

# Real generations at the thesis's scale with the time split (issue 4 item 5; docs/benchmarks.md).
add_executable(bench_thesis_scale bench_thesis_scale.cpp)
target_link_libraries(bench_thesis_scale PRIVATE tpg_lib nlohmann_json::nlohmann_json)

add_custom_target(benchmarks DEPENDS ${TPG_BENCHMARKS} callgrind_workload bench_thesis_scale)
