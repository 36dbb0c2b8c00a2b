# libFuzzer targets (issue 13): each reads one kind of untrusted input the way the tool does and must never
# crash, hang or leak, whatever the bytes; a bad input is an fbsched::Error and nothing else. Seed corpora
# are in fuzz/corpus/<target>/; bench/fuzz.sh runs each for a set time.
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fbsched::fbsched)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
