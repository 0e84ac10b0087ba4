find_package(benchmark REQUIRED)

# tests/bench/bench_<topic>.cpp → hg_bench_<topic>. Never run by ctest: benchmarks report
# ratios against their baselines (KDL, PCL) measured in the same run.
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
list(REMOVE_ITEM bench_sources "${CMAKE_CURRENT_SOURCE_DIR}/bench_viewport.cpp")
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  string(REPLACE "bench_" "" topic ${name})
  add_executable(hg_bench_${topic} ${source})
  target_link_libraries(hg_bench_${topic} PRIVATE handguide::core hg_test_support hg_kdl_reference
                        benchmark::benchmark)
  hg_set_warnings(hg_bench_${topic})
endforeach()

# The viewport's frame time along a fixed camera path (a Qt program: it needs an X server).
if(TARGET handguide::widgets)
  # The bench's old path only (a QOpenGLWidget); the app draws into a native window.
  find_package(Qt6 REQUIRED COMPONENTS Test OpenGLWidgets)
  add_executable(hg_bench_viewport bench_viewport.cpp)
  target_include_directories(hg_bench_viewport PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(hg_bench_viewport PRIVATE handguide::widgets Qt6::OpenGLWidgets Qt6::Test)
  hg_set_warnings(hg_bench_viewport)
endif()
