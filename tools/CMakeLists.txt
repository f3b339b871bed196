# The gripsim command line (CLI11). Each command lives in its own cmd_*.cpp.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_subdirectory(make_hand)  # gripsim-make-hand: models/barrett from BarrettGeometry

add_executable(gripsim
  gripsim/main.cpp
  gripsim/cmd_shapes.cpp
  gripsim/cmd_rank.cpp
  gripsim/options.cpp
  gripsim/output.cpp
)
target_include_directories(gripsim PRIVATE gripsim)
# The one version: --version and the campaign store's meta both print project(VERSION).
target_compile_definitions(gripsim PRIVATE GRIPSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(gripsim PRIVATE gripsim_io gripsim_core CLI11::CLI11 nlohmann_json::nlohmann_json)
# build/gripsim, as docs/design.md §Contract promises.
set_target_properties(gripsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(GRIPSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_rank bench/bench_rank.cpp)
  target_link_libraries(bench_rank PRIVATE gripsim_io gripsim_core benchmark::benchmark)
  target_compile_definitions(bench_rank PRIVATE GRIPSIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
endif()

# gripsim analyse and draw: the thesis's analyses, the epsilon baseline, 2D figures.
target_sources(gripsim PRIVATE gripsim/cmd_analyse.cpp gripsim/cmd_draw.cpp)
target_link_libraries(gripsim PRIVATE gripsim_quality)
if(GRIPSIM_BUILD_BENCH)
  add_executable(bench_analyse bench/bench_analyse.cpp)
  target_link_libraries(bench_analyse PRIVATE gripsim_io gripsim_quality benchmark::benchmark)
endif()

# gripsim campaign, export and merge; the campaign throughput benchmark.
target_sources(gripsim PRIVATE gripsim/cmd_campaign.cpp)
target_link_libraries(gripsim PRIVATE gripsim_campaign)
# `--mpi` (one shard per rank, rank 0 merges) only when OpenMPI is installed.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(gripsim PRIVATE GRIPSIM_WITH_MPI)
  target_link_libraries(gripsim PRIVATE MPI::MPI_CXX)
endif()
if(GRIPSIM_BUILD_BENCH)
  add_executable(bench_campaign bench/bench_campaign.cpp)
  target_link_libraries(bench_campaign PRIVATE gripsim_campaign benchmark::benchmark)
endif()

# gripsim simulate: one physics trial; whole-trial throughput benchmark, and the trial rate
# beside the physics anchor (tools/bench_physics_speed.sh).
target_sources(gripsim PRIVATE gripsim/cmd_simulate.cpp)
target_link_libraries(gripsim PRIVATE gripsim_physics)
if(GRIPSIM_BUILD_BENCH)
  add_executable(bench_trial bench/bench_trial.cpp)
  target_link_libraries(bench_trial PRIVATE gripsim_physics gripsim_io benchmark::benchmark)
  add_executable(bench_trial_rate bench/bench_trial_rate.cpp)
  target_link_libraries(bench_trial_rate PRIVATE gripsim_physics gripsim_io)
endif()

# gripsim snapshot: trials rendered off-screen; the renderer's frame-rate benchmark.
target_sources(gripsim PRIVATE gripsim/cmd_snapshot.cpp)
target_link_libraries(gripsim PRIVATE gripsim_render)
# gripsim select: the ranking's best candidates tried in physics, the one that holds.
target_sources(gripsim PRIVATE gripsim/cmd_select.cpp)
if(GRIPSIM_BUILD_BENCH)
  add_executable(bench_render bench/bench_render.cpp)
  target_link_libraries(bench_render PRIVATE gripsim_render gripsim_io benchmark::benchmark)
endif()

# gripsim report: the criterion-versus-success report of a campaign database.
target_sources(gripsim PRIVATE gripsim/cmd_report.cpp)
target_link_libraries(gripsim PRIVATE gripsim_report)

# gripsim fidelity: the physics oracle's convergence study and friction-law ramp.
target_sources(gripsim PRIVATE gripsim/cmd_fidelity.cpp)
