find_package(benchmark REQUIRED)

# tests/bench/bench_<topic>.cpp → hg_bench_<topic>. Never run by ctest: benchmarks report
# ratios against their baselines (KDL, PCL) measured in the same run.
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  string(REPLACE "bench_" "" topic ${name})
  add_executable(hg_bench_${topic} ${source})
  target_link_libraries(hg_bench_${topic} PRIVATE handguide::core hg_test_support hg_kdl_reference
                        benchmark::benchmark)
  hg_set_warnings(hg_bench_${topic})
endforeach()
