cmake_minimum_required(VERSION 3.25)
project(fbsched VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FBSCHED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FBSCHED_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FBSCHED_BUILD_PYTHON "Build the Python module (pybind11, numpy)" ON)
# Memory safety (issue 13): AddressSanitizer and UndefinedBehaviorSanitizer on everything (library, tool,
# tests); scripts/test.sh runs the fast tests with it. Any error aborts the test.
option(FBSCHED_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets under fuzz/ (needs clang: CC=clang CXX=clang++); implies the sanitizers.
option(FBSCHED_FUZZ "Build the libFuzzer targets (clang only)" OFF)
# Unity builds (issue 29): each target's files compiled a batch of 16 at a time, so the heavy headers (json,
# fmt, yaml-cpp, gtest, HEALPix) are parsed once a batch instead of once a file: a clean Release build in about
# a third of the time. An incremental rebuild recompiles the changed file's batch: developers editing one file
# at a time may prefer -DFBSCHED_UNITY=OFF.
option(FBSCHED_UNITY "Unity (batched) builds" ON)
if(FBSCHED_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
pkg_check_modules(HEALPIX REQUIRED IMPORTED_TARGET healpix_cxx)
find_package(SQLite3 REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# The operations service (issue 15): cpp-httplib (Debian libcpp-httplib-dev, built with OpenSSL, zlib and
# brotli, whose headers its pkg-config flags pull in).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# Distributed training (issue 7): Open MPI when present; without it `train de` runs in one process.
find_package(MPI COMPONENTS CXX)

add_compile_options(-Wall -Wextra -Wpedantic)
if(FBSCHED_SANITIZE OR FBSCHED_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FBSCHED_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FBSCHED_FUZZ needs clang (configure with CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The compiled-in default configuration: config/defaults.yaml becomes a string constant.
file(READ ${CMAKE_SOURCE_DIR}/config/defaults.yaml FBSCHED_DEFAULTS_YAML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/defaults.yaml)
configure_file(${CMAKE_SOURCE_DIR}/src/io/defaults.cpp.in ${CMAKE_BINARY_DIR}/generated/defaults.cpp @ONLY)
# The paper's published Tables 5 and 6 (config/paper_results.json), for `metrics --paper` and the report.
file(READ ${CMAKE_SOURCE_DIR}/config/paper_results.json FBSCHED_PAPER_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/paper_results.json)
configure_file(${CMAKE_SOURCE_DIR}/src/metrics/paper_results.cpp.in ${CMAKE_BINARY_DIR}/generated/paper_results.cpp @ONLY)

# One library a layer (DESIGN.md, Layers; the README's architecture section), each linking only the layers it
# may use, so a low layer cannot link against a high one; tests/util/test_layers.cpp checks every #include
# against the same table. cairo, cpp-httplib and MPI are linked only where they are used.
if(FBSCHED_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the layers go into the Python module's shared object too
endif()
function(fbsched_layer name)
  cmake_parse_arguments(L "" "" "USES;PUBLIC_LIBS;PRIVATE_LIBS;EXTRA_SOURCES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(fbsched_${name} STATIC ${sources} ${L_EXTRA_SOURCES})
  target_include_directories(fbsched_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  foreach(dep ${L_USES})
    target_link_libraries(fbsched_${name} PUBLIC fbsched_${dep})
  endforeach()
  target_link_libraries(fbsched_${name} PUBLIC ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
endfunction()

find_package(Threads REQUIRED)
fbsched_layer(util PUBLIC_LIBS fmt::fmt Threads::Threads)
target_compile_definitions(fbsched_util PUBLIC FBSCHED_VERSION="${PROJECT_VERSION}")
if(MPI_CXX_FOUND)
  target_compile_definitions(fbsched_util PRIVATE FBSCHED_HAVE_MPI=1)
  target_link_libraries(fbsched_util PRIVATE MPI::MPI_CXX)
endif()
fbsched_layer(astro USES util PUBLIC_LIBS PkgConfig::ERFA)
# healpix_cxx's pkg-config adds -fopenmp; we do not use OpenMP, so take only its include dir and library.
fbsched_layer(sky USES astro util PUBLIC_LIBS ${HEALPIX_LINK_LIBRARIES})
target_include_directories(fbsched_sky SYSTEM PUBLIC ${HEALPIX_INCLUDE_DIRS})
fbsched_layer(weather USES astro util)
fbsched_layer(observatory USES sky astro util)
fbsched_layer(scheduler USES observatory sky weather astro util)
fbsched_layer(sim USES scheduler observatory sky weather astro util PUBLIC_LIBS nlohmann_json::nlohmann_json)
fbsched_layer(metrics USES sim sky astro util PUBLIC_LIBS nlohmann_json::nlohmann_json
              EXTRA_SOURCES ${CMAKE_BINARY_DIR}/generated/paper_results.cpp)
fbsched_layer(io USES metrics sim scheduler observatory sky weather astro util
              PUBLIC_LIBS SQLite::SQLite3 yaml-cpp nlohmann_json::nlohmann_json
              EXTRA_SOURCES ${CMAKE_BINARY_DIR}/generated/defaults.cpp)
fbsched_layer(train USES io metrics sim util)
fbsched_layer(ensemble USES io metrics sim util)
fbsched_layer(ops USES io sim util PRIVATE_LIBS PkgConfig::HTTPLIB)
fbsched_layer(report USES io metrics util PRIVATE_LIBS PkgConfig::CAIRO)
fbsched_layer(setup USES train io sim)
# The whole library, as one target for the tool, the Python module, tests and benchmarks.
add_library(fbsched INTERFACE)
target_link_libraries(fbsched INTERFACE fbsched_setup fbsched_train fbsched_ensemble fbsched_ops fbsched_report)
add_library(fbsched::fbsched ALIAS fbsched)

add_executable(fbsched_cli ${CMAKE_SOURCE_DIR}/apps/fbsched/main.cpp)
file(GLOB FBSCHED_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/fbsched/cmd_*.cpp)
target_sources(fbsched_cli PRIVATE ${FBSCHED_APP_SOURCES})
set_target_properties(fbsched_cli PROPERTIES OUTPUT_NAME fbsched RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(fbsched_cli PRIVATE fbsched::fbsched CLI11::CLI11)
# The tool starts MPI sessions for `train de` and `ensemble` under mpirun (util/mpi.hpp needs no MPI header).

# Files that define a helper of the same name as a neighbour's in their anonymous namespace: compiled alone in
# a unity build.
set_source_files_properties(
  ${CMAKE_SOURCE_DIR}/src/scheduler/constraints.cpp ${CMAKE_SOURCE_DIR}/src/metrics/metrics_json.cpp
  ${CMAKE_SOURCE_DIR}/apps/fbsched/cmd_sky.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

if(FBSCHED_BUILD_PYTHON AND NOT FBSCHED_SANITIZE AND NOT FBSCHED_FUZZ)
  add_subdirectory(python)
endif()
if(FBSCHED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FBSCHED_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FBSCHED_FUZZ)
  add_subdirectory(fuzz)
endif()

# The per-time-step kernels: no errno from math functions so sqrt and friends inline and vectorise; the sky
# brightness kernel also has an AVX2 clone, and no FMA contraction keeps both clones' bits the same.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/sky/brightness.cpp ${CMAKE_SOURCE_DIR}/src/sky/conditions.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-fopenmp-simd;-ffp-contract=off")
# The slew kernel also has an AVX2 clone; no FMA contraction so that it and the scalar path agree bit for bit.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/observatory/observatory.cpp PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-fno-trapping-math;-fopenmp-simd;-ffp-contract=off")
