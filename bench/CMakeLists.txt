# Benchmarks (Google Benchmark); not part of ctest. Run them on an idle machine, see docs/benchmarks.md.
set(TPG_BENCHMARKS bench_interpreter bench_decision bench_generation bench_training bench_bipedal)
foreach(name IN LISTS TPG_BENCHMARKS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tpg_lib benchmark::benchmark)
endforeach()

# A fixed workload without Google Benchmark, for instruction counts under callgrind (bench/callgrind.sh).
add_executable(callgrind_workload callgrind_workload.cpp)
target_link_libraries(callgrind_workload PRIVATE tpg_lib)

add_custom_target(benchmarks DEPENDS ${TPG_BENCHMARKS} callgrind_workload)
