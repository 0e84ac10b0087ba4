# handguide::synthetic — synthetic robot cells with their ground truth: the robot at q among a
# floor, a table, a wall and clutter as one or two viewpoints see it, ideal or made like a
# headset's spatial mesh (TSDF fusion, warp, holes, fragments). `handguide-cli scene`, the tests
# and the benchmarks make their scenes with it; the desktop app and the product library do not
# link it (core/registration/README.md#synthetic-scenes).
add_library(handguide_synthetic STATIC synthetic_scene.cpp synthetic_scene.hpp tsdf_fusion.cpp
            tsdf_fusion.hpp scene_realism.cpp scene_realism.hpp)
add_library(handguide::synthetic ALIAS handguide_synthetic)
set_target_properties(handguide_synthetic PROPERTIES OUTPUT_NAME handguide-synthetic
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(handguide_synthetic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handguide_synthetic PUBLIC handguide::core)
hg_set_warnings(handguide_synthetic)
