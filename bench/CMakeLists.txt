find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fbsched::fbsched benchmark::benchmark benchmark::benchmark_main)
endforeach()

# Our eDE against pagmo2's DE and SaDE (Debian libpagmo-dev), when pagmo is installed.
find_package(pagmo CONFIG QUIET)
if(pagmo_FOUND)
  add_executable(compare_de ${CMAKE_CURRENT_SOURCE_DIR}/compare_de.cpp)
  target_link_libraries(compare_de PRIVATE fbsched::fbsched Pagmo::pagmo)
else()
  message(STATUS "pagmo not found: bench/compare_de is not built")
endif()

# The service's latency under concurrent clients (issue 15).
add_executable(serve_latency ${CMAKE_CURRENT_SOURCE_DIR}/serve_latency.cpp)
target_link_libraries(serve_latency PRIVATE fbsched::fbsched PkgConfig::HTTPLIB)
