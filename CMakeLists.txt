cmake_minimum_required(VERSION 3.22)
project(gripsim VERSION 0.1.0 LANGUAGES C CXX)

# Layers, one way only (docs/design.md §Layers): core (Eigen) <- core/io (OpenCV, assimp, files)
# <- sim (Bullet, OSMesa, campaigns) <- tools (the gripsim command line).
option(GRIPSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRIPSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GRIPSIM_CORE_ONLY "Build only the Eigen-only core and its tests" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# Hardening. GRIPSIM_SANITIZE: everything under AddressSanitizer and
# UndefinedBehaviorSanitizer (UB aborts, so a test sees it). GRIPSIM_FUZZ (clang only): the
# libraries get libFuzzer's coverage hooks and tests/fuzz builds one harness per input reader.
option(GRIPSIM_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(GRIPSIM_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(GRIPSIM_SANITIZE OR GRIPSIM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRIPSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRIPSIM_FUZZ needs clang: CC=clang CXX=clang++ cmake ... -DGRIPSIM_FUZZ=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

if(GRIPSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
if(NOT GRIPSIM_CORE_ONLY)
  add_subdirectory(core/io)
  add_subdirectory(sim)
  add_subdirectory(tools)
  # The Python module when pybind11 is installed. Not under the sanitizers: a
  # sanitized extension loads into python3 only with libasan preloaded, and LeakSanitizer then
  # reports the interpreter's own allocations kept at exit; the C++ behind the module is the
  # library the sanitized suite already runs.
  # Debian's interpreter, whose numpy, pytest and pybind11 install-deps installs (a pyenv
  # python3 earlier on PATH has none of them); -DPython_EXECUTABLE=... chooses another.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(STATUS "pybind11 not found: no Python module (tools/install-deps.sh installs pybind11-dev)")
  elseif(GRIPSIM_SANITIZE OR GRIPSIM_FUZZ)
    message(STATUS "Python module and its test skipped under GRIPSIM_SANITIZE / GRIPSIM_FUZZ")
  else()
    # The libraries as position-independent code, so that the one build of each links into
    # the programs and into the module (a shared object) alike.
    set_target_properties(gripsim_core gripsim_quality gripsim_io gripsim_physics gripsim_render gripsim_campaign
      PROPERTIES POSITION_INDEPENDENT_CODE ON)
    add_subdirectory(python)
  endif()
endif()
if(GRIPSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
