cmake_minimum_required(VERSION 3.20)
project(rolldem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(box2d REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
# a * b + c rounded twice, as written, on every instruction set: the SIMD builds of the force
# pass's fast path and ROLLDEM_NATIVE then give the baseline build's bits (src/contact_batch.h).
add_compile_options(-ffp-contract=off)
# Tune the scalar code for this machine's CPU (the force pass's SIMD builds are chosen at run
# time either way); the binaries then run only on CPUs like it, so it is off by default.
option(ROLLDEM_NATIVE "Compile with -march=native" OFF)
if(ROLLDEM_NATIVE)
  add_compile_options(-march=native)
endif()

# The engine: physics in double precision; Box2D only for candidate pairs.
add_library(rolldem_core
  src/aligned_vector.cpp
  src/contact_law.cpp
  src/grains.cpp
  src/walls.cpp
  src/footing.cpp
  src/plate_friction.cpp
  src/broad_phase.cpp
  src/pair_edits.cpp
  src/pair_scan.cpp
  src/contact_store.cpp
  src/force_pass.cpp
  src/contact_batch.cpp
  src/load_scatter.cpp
  src/simd_level.cpp
  src/integrator.cpp
  src/stability.cpp
  src/energy.cpp
  src/simulation.cpp
  src/thread_count.cpp
  src/thread_balance.cpp
  src/thread_team.cpp
  src/checkpoint.cpp
  src/stop_signal.cpp
  src/atomic_file.cpp
  src/nominal_strain.cpp
  src/vtk_writer.cpp
  src/progress.cpp
  src/plot_script.cpp
)
target_include_directories(rolldem_core PUBLIC src)
# The force pass's lanes and the leapfrog's vectorize only when the compiler may evaluate both
# sides of a select: sqrt without errno and floating-point operations that do not trap (no
# result changes; rounding is still IEEE round-to-nearest, and -ffp-contract=off above keeps
# every rounding).
set_source_files_properties(src/contact_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The leapfrog's 8-double vector types never cross a call that is not inlined, so GCC's note on
# their calling convention (-Wpsabi) does not apply.
set_source_files_properties(src/integrator.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-Wno-psabi")
target_compile_definitions(rolldem_core PRIVATE ROLLDEM_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
target_link_libraries(rolldem_core PUBLIC box2d::box2d Eigen3::Eigen OpenMP::OpenMP_CXX)

# Command-line front ends share the parameter flags and the configuration files.
add_library(rolldem_cli
  src/contact_flags.cpp
  src/config_file.cpp
)
target_include_directories(rolldem_cli PUBLIC src)
target_link_libraries(rolldem_cli PUBLIC rolldem_core CLI11::CLI11)

# Scenes: small files that build a Simulation from a definition with defaults.
add_library(rolldem_scenes
  scenes/pair_lab.cpp
  scenes/hex_lattice.cpp
  scenes/panel.cpp
  scenes/slope.cpp
  scenes/settle.cpp
  scenes/random_packing.cpp
  scenes/scene_run.cpp
  scenes/scene_flags.cpp
  scenes/quality_presets.cpp
  scenes/panel_cli.cpp
  scenes/pair_cli.cpp
)
target_include_directories(rolldem_scenes PUBLIC scenes)
target_link_libraries(rolldem_scenes PUBLIC rolldem_cli)

add_executable(rolldem-pair scenes/rolldem_pair_main.cpp)
target_link_libraries(rolldem-pair PRIVATE rolldem_scenes)

add_executable(rolldem-panel scenes/rolldem_panel_main.cpp)
target_link_libraries(rolldem-panel PRIVATE rolldem_scenes)

add_executable(rolldem-slope scenes/rolldem_slope_main.cpp)
target_link_libraries(rolldem-slope PRIVATE rolldem_scenes)

# Parameter sweeps: runs of a scene executable as separate processes.
add_library(rolldem_sweep
  tools/sweep/sweep_axes.cpp
  tools/sweep/run_folder.cpp
  tools/sweep/run_status.cpp
  tools/sweep/process_pool.cpp
  tools/sweep/sweep_runner.cpp
  tools/sweep/sweep_summary.cpp
  tools/sweep/run_files.cpp
)
target_include_directories(rolldem_sweep PUBLIC tools/sweep)
target_link_libraries(rolldem_sweep PUBLIC rolldem_cli)

add_executable(rolldem-sweep tools/sweep/sweep_main.cpp)
target_link_libraries(rolldem-sweep PRIVATE rolldem_sweep)

# The speed-against-accuracy study (docs/speed-accuracy.md): subcommands in
# tools/study/*_command.cpp (linked as objects so their static registrations stay), the pieces
# they share and test in the rolldem_study library.
file(GLOB ROLLDEM_STUDY_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/study/*_command.cpp)
file(GLOB ROLLDEM_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/study/*.cpp)
list(REMOVE_ITEM ROLLDEM_STUDY_SOURCES ${ROLLDEM_STUDY_COMMANDS} ${CMAKE_CURRENT_SOURCE_DIR}/tools/study/study_main.cpp)
add_library(rolldem_study STATIC ${ROLLDEM_STUDY_SOURCES})
target_include_directories(rolldem_study PUBLIC tools/study)
target_link_libraries(rolldem_study PUBLIC rolldem_scenes rolldem_sweep)
add_executable(rolldem-study tools/study/study_main.cpp ${ROLLDEM_STUDY_COMMANDS})
target_link_libraries(rolldem-study PRIVATE rolldem_study)

add_executable(rolldem-bench tools/bench_main.cpp)
target_link_libraries(rolldem-bench PRIVATE rolldem_scenes)

enable_testing()
add_subdirectory(tests)

add_executable(rolldem-box2d-probe tools/box2d_probe.cpp)
target_link_libraries(rolldem-box2d-probe PRIVATE rolldem_scenes)

# Several steps a sweep against separate passes, for the scale target in docs/benchmarks.md.
add_executable(rolldem-wavefront tools/wavefront_probe.cpp)
target_link_libraries(rolldem-wavefront PRIVATE rolldem_scenes)

# One core's memory bandwidth, for the limit per contact in docs/benchmarks.md.
add_executable(rolldem-stream tools/stream_probe.cpp)
# A cache line's round trip between two CPUs, beside the 2-thread ratio in docs/benchmarks.md.
add_executable(rolldem-cores tools/core_probe.cpp)
target_link_libraries(rolldem-cores PRIVATE rolldem_cli Threads::Threads)
