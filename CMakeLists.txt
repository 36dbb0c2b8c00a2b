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
configure_file(${CMAKE_SOURCE_DIR}/src/io/paper_results.cpp.in ${CMAKE_BINARY_DIR}/generated/paper_results.cpp @ONLY)

file(GLOB_RECURSE FBSCHED_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(fbsched ${FBSCHED_SOURCES} ${CMAKE_BINARY_DIR}/generated/defaults.cpp
                    ${CMAKE_BINARY_DIR}/generated/paper_results.cpp)
add_library(fbsched::fbsched ALIAS fbsched)
target_include_directories(fbsched PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(fbsched PUBLIC FBSCHED_VERSION="${PROJECT_VERSION}")
# healpix_cxx's pkg-config adds -fopenmp; we do not use OpenMP, so take only its include dir and library.
target_include_directories(fbsched SYSTEM PUBLIC ${HEALPIX_INCLUDE_DIRS})
target_link_libraries(fbsched PUBLIC PkgConfig::ERFA ${HEALPIX_LINK_LIBRARIES} SQLite::SQLite3 PkgConfig::CAIRO yaml-cpp fmt::fmt
                      nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
if(MPI_CXX_FOUND)
  target_compile_definitions(fbsched PRIVATE FBSCHED_HAVE_MPI=1)
  target_link_libraries(fbsched PUBLIC MPI::MPI_CXX)
endif()
find_package(Threads REQUIRED)
target_link_libraries(fbsched PUBLIC Threads::Threads)

add_executable(fbsched_cli ${CMAKE_SOURCE_DIR}/apps/fbsched/main.cpp)
file(GLOB FBSCHED_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/fbsched/cmd_*.cpp)
target_sources(fbsched_cli PRIVATE ${FBSCHED_APP_SOURCES})
set_target_properties(fbsched_cli PROPERTIES OUTPUT_NAME fbsched RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(fbsched_cli PRIVATE fbsched::fbsched CLI11::CLI11)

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

# The per-time-step kernels: no errno from math functions so sqrt and friends inline and vectorise.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/sky/brightness.cpp ${CMAKE_SOURCE_DIR}/src/sky/conditions.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
# The slew kernel also has an AVX2 clone; no FMA contraction so that it and the scalar path agree bit for bit.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/observatory/observatory.cpp PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-fno-trapping-math;-fopenmp-simd;-ffp-contract=off")
