# Benchmark programs (not built by default: `make bench_force_assembly`).
add_executable(bench_force_assembly EXCLUDE_FROM_ALL force_assembly.cc)
target_link_libraries(bench_force_assembly valsalva)
deal_ii_setup_target(bench_force_assembly)
