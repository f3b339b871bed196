# One test file per source file (docs/design.md §Tests). Test data lives in tests/data, inside
# the repository (nothing here reads a file outside it).
set(GRIPSIM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(gripsim_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRIPSIM_TEST_DATA="${GRIPSIM_TEST_DATA}"
    GRIPSIM_EXE="$<$<TARGET_EXISTS:gripsim>:$<TARGET_FILE:gripsim>>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# core: Eigen only
gripsim_test(test_error gripsim_core)
gripsim_test(test_format gripsim_core)
gripsim_test(test_proportion gripsim_core)
gripsim_test(test_contour gripsim_core)
gripsim_test(test_polygon gripsim_core)
gripsim_test(test_regions gripsim_core)
gripsim_test(test_grasp gripsim_core)
gripsim_test(test_barrett gripsim_core)
gripsim_test(test_configuration gripsim_core)
gripsim_test(test_criteria gripsim_core)
gripsim_test(test_ranking gripsim_core)
gripsim_test(test_learned_weights gripsim_core)
gripsim_test(test_analysis gripsim_core)
gripsim_test(test_epsilon gripsim_quality)

if(NOT GRIPSIM_CORE_ONLY)
  gripsim_test(test_contour_file gripsim_io)
  gripsim_test(test_files gripsim_io)
  gripsim_test(test_weights_file gripsim_io)
  gripsim_test(test_image gripsim_io opencv::imgcodecs opencv::imgproc opencv::core)
  gripsim_test(test_mesh gripsim_io)
  gripsim_test(test_shape_source gripsim_io)
  gripsim_test(test_pose_invariance gripsim_io)  # rigid motions and mirror images
  gripsim_test(test_cli gripsim_io)
  gripsim_test(test_draw gripsim_io)
  gripsim_test(test_raster gripsim_io opencv::imgcodecs opencv::core)
  gripsim_test(test_analysis_cli gripsim_core)
  add_dependencies(test_analysis_cli gripsim)
  add_dependencies(test_cli gripsim)
  find_package(nlohmann_json REQUIRED)
  gripsim_test(test_ranking_tables nlohmann_json::nlohmann_json)  # configurations.csv checked from its columns
  add_dependencies(test_ranking_tables gripsim)
  gripsim_test(test_readme gripsim_core)  # the README's examples and options against the program
  target_compile_definitions(test_readme PRIVATE GRIPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_readme gripsim)
  target_compile_definitions(test_cli PRIVATE GRIPSIM_PROJECT_VERSION="${PROJECT_VERSION}")
  gripsim_test(test_hand_model gripsim_physics gripsim_hand_description)
  gripsim_test(test_renderer gripsim_render)
  gripsim_test(test_snapshot gripsim_render)
  add_dependencies(test_snapshot gripsim)
endif()

# Campaigns: file, store and runner with a fake trial; one end-to-end run of gripsim.
if(NOT GRIPSIM_CORE_ONLY)
  find_package(SQLite3 REQUIRED)
  gripsim_test(test_campaign_file gripsim_campaign)
  gripsim_test(test_campaign_store gripsim_campaign SQLite::SQLite3)
  gripsim_test(test_campaign_runner gripsim_campaign)
  add_dependencies(test_campaign_runner gripsim)  # the end-to-end tests run the command
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)  # gripsim has --mpi: test it with two local ranks
    target_compile_definitions(test_campaign_runner PRIVATE GRIPSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# Physics trials: the settings' table of keys, the engines' registry, the physics' own math, the
# extruded object, the scene, the friction law, whole trials.
if(NOT GRIPSIM_CORE_ONLY)
  gripsim_test(test_field gripsim_physics)
  gripsim_test(test_physics_settings gripsim_physics)
  gripsim_test(test_engine gripsim_physics)
  gripsim_test(test_rigid gripsim_physics)
  gripsim_test(test_object_body gripsim_physics gripsim_io)
  gripsim_test(test_object_model gripsim_physics)
  gripsim_test(test_mujoco_engine gripsim_physics)
  # The adapter's private model cache against a plain compile: the adapter's header and MuJoCo.
  gripsim_test(test_mujoco_model gripsim_physics ${MUJOCO_LIBRARY})
  target_include_directories(test_mujoco_model PRIVATE ${PROJECT_SOURCE_DIR}/sim/physics/mujoco)
  target_include_directories(test_mujoco_model SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  gripsim_test(test_grip_wrench gripsim_physics)
  find_package(nlohmann_json REQUIRED)
  gripsim_test(test_trial gripsim_physics gripsim_io nlohmann_json::nlohmann_json)
  add_dependencies(test_trial gripsim)  # runs gripsim simulate
  gripsim_test(test_trial_samples gripsim_physics gripsim_io nlohmann_json::nlohmann_json)
  gripsim_test(test_step_profile gripsim_physics gripsim_io)
  add_dependencies(test_trial_samples gripsim)  # runs gripsim simulate --samples
  gripsim_test(test_select gripsim_campaign gripsim_io nlohmann_json::nlohmann_json)
  add_dependencies(test_select gripsim)  # runs gripsim select
endif()

# Hardening: malformed inputs, the determinism golden hash, store faults (through
# the real executable); libFuzzer harnesses in tests/fuzz (clang, -DGRIPSIM_FUZZ=ON).
if(NOT GRIPSIM_CORE_ONLY)
  # One process, not one per test: it prints the total count of inputs tried.
  add_executable(test_malformed_inputs test_malformed_inputs.cpp)
  target_link_libraries(test_malformed_inputs PRIVATE gripsim_campaign gripsim_render gripsim_io opencv::imgcodecs opencv::imgproc
    opencv::core GTest::gtest_main)
  target_compile_definitions(test_malformed_inputs PRIVATE GRIPSIM_EXE="$<TARGET_FILE:gripsim>")
  add_dependencies(test_malformed_inputs gripsim)
  add_test(NAME test_malformed_inputs COMMAND test_malformed_inputs)
  gripsim_test(test_determinism_golden gripsim_campaign)
  add_dependencies(test_determinism_golden gripsim)
  gripsim_test(test_store_faults gripsim_campaign)
  add_dependencies(test_store_faults gripsim)
  gripsim_test(test_trial_watchdog gripsim_campaign)
  gripsim_test(test_trial_fields gripsim_physics)
  gripsim_test(test_fidelity gripsim_campaign)
endif()
if(GRIPSIM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The criterion-versus-success report: statistics against independent references,
# a synthetic campaign database written through the store, the command's errors.
if(NOT GRIPSIM_CORE_ONLY)
  gripsim_test(test_report_stats gripsim_report)
  gripsim_test(test_learned_model gripsim_report)
  gripsim_test(test_loop_compare gripsim_core)  # tools/loop_compare.py
  target_compile_definitions(test_loop_compare PRIVATE GRIPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gripsim_test(test_compare_trials gripsim_core)  # tools/compare_trials.py (make demo)
  target_compile_definitions(test_compare_trials PRIVATE GRIPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gripsim_test(test_report_engines gripsim_report)
  # The section's pair logic, through the report's private vocabulary.
  target_include_directories(test_report_engines PRIVATE ${PROJECT_SOURCE_DIR}/sim/report/src)
  gripsim_test(test_report gripsim_report gripsim_campaign SQLite::SQLite3)
  add_dependencies(test_report gripsim)  # runs gripsim report
  gripsim_test(test_engine_snapshots gripsim_campaign)  # tools/engine_snapshots.py
  target_compile_definitions(test_engine_snapshots PRIVATE GRIPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_engine_snapshots gripsim)
  gripsim_test(test_gallery gripsim_campaign)  # tools/gallery.py
  target_compile_definitions(test_gallery PRIVATE GRIPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_gallery gripsim)
endif()
