# Fuzz targets: tests/fuzz/<name>_fuzz.cpp, seed corpus in tests/fuzz/corpus/<name>/.
# - Every ordinary build replays the committed corpus through each target
#   (replay_main.cpp): test fuzz_replay_<name>, label fuzz.
# - With HG_BUILD_FUZZERS (the `fuzz` preset, clang) this folder is the whole build: the
#   targets are libFuzzer programs with ASan and UBSan, linked against only the parsers they
#   exercise (hg_fuzz_parsers), and test fuzz_<name> runs each for HG_FUZZ_SECONDS.
file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp")

if(NOT HG_BUILD_FUZZERS)
  foreach(source IN LISTS fuzz_sources)
    get_filename_component(target ${source} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" corpus ${target})
    add_executable(${target}_replay ${source} replay_main.cpp)
    target_link_libraries(${target}_replay PRIVATE handguide::core)
    target_include_directories(${target}_replay PRIVATE ${PROJECT_SOURCE_DIR})
    hg_set_warnings(${target}_replay)
    add_test(NAME fuzz_replay_${corpus}
             COMMAND ${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
    set_tests_properties(fuzz_replay_${corpus} PROPERTIES LABELS fuzz)
  endforeach()
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HG_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
endif()
set(HG_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz_<name> test fuzzes at most")
# A fixed seed and a fixed number of inputs make CI's run a prefix of one deterministic sequence
# that was run to the end before committing: a CI run can only fail on a change, never on luck.
# Fuzz longer by hand with other seeds (README "Reliability").
set(HG_FUZZ_RUNS 20000 CACHE STRING "Inputs each fuzz_<name> test tries at most")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

# The parsers that take outside input, and what they need: a small slice of handguide_core, so
# the sanitized build stays a few minutes on two cores.
set(core "${PROJECT_SOURCE_DIR}/core")
add_library(hg_fuzz_parsers STATIC
  ${core}/common/atomic_file.cpp ${core}/common/error.cpp
  ${core}/model/chain.cpp ${core}/model/mesh_cache.cpp ${core}/model/mesh_io.cpp ${core}/model/model_loader.cpp
  ${core}/model/srdf.cpp
  ${core}/model/package_resolver.cpp ${core}/model/primitives.cpp ${core}/model/robot_model.cpp
  ${core}/model/triangle_mesh.cpp ${core}/model/xacro.cpp
  ${core}/model/xacro_expression.cpp
  ${core}/registration/scan_io.cpp
  ${core}/link/rsi_protocol.cpp
  ${core}/trajectory/trajectory.cpp ${core}/trajectory/trajectory_io.cpp
  ${core}/headset/headset_codec.cpp)
target_include_directories(hg_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hg_fuzz_parsers PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model assimp::assimp PkgConfig::TINYXML2 nlohmann_json::nlohmann_json)
target_compile_options(hg_fuzz_parsers PRIVATE -fsanitize=fuzzer-no-link)
hg_set_warnings(hg_fuzz_parsers)

foreach(source IN LISTS fuzz_sources)
  get_filename_component(target ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" corpus ${target})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE hg_fuzz_parsers)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  hg_set_warnings(${target})
  # New inputs go to the build tree (the first folder); the committed seeds are read, never
  # written. A crash leaves its input in build/fuzz/tests/fuzz/<name>-crash-*.
  set(found "${CMAKE_CURRENT_BINARY_DIR}/found/${corpus}")
  file(MAKE_DIRECTORY ${found})
  add_test(NAME fuzz_${corpus}
           COMMAND ${target} -seed=1 -runs=${HG_FUZZ_RUNS} -max_total_time=${HG_FUZZ_SECONDS}
                   -timeout=10 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${corpus}-
                   ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  math(EXPR timeout "${HG_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${corpus} PROPERTIES LABELS fuzz TIMEOUT ${timeout} ENVIRONMENT
                      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()
