find_package(GTest REQUIRED)
include(GoogleTest)
# Test files with a helper of the same name as a neighbour's (dir_for, slurp, tmp): compiled alone in a unity
# build (CMakeLists.txt FBSCHED_UNITY).
set_source_files_properties(apps/test_cli_telescopes.cpp apps/test_cli_too_events.cpp apps/test_cli_train.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# One test executable per module folder, one test file per source file.
foreach(module util astro sky weather io observatory scheduler sim metrics report train ops ensemble apps)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(TEST_SOURCES)
    add_executable(test_${module} ${TEST_SOURCES})
    target_link_libraries(test_${module} PRIVATE fbsched::fbsched GTest::gtest GTest::gtest_main PkgConfig::HTTPLIB PkgConfig::CAIRO)
    target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${module} PRIVATE FBSCHED_CLI="$<TARGET_FILE:fbsched_cli>"
                               FBSCHED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_dependencies(test_${module} fbsched_cli)
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The Python module's tests (pytest), when the module is built.
if(FBSCHED_PYTHON_MODULE_DIR)
  add_test(NAME python.fbsched COMMAND ${FBSCHED_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                       ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.fbsched PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${FBSCHED_PYTHON_MODULE_DIR};FBSCHED_CLI=$<TARGET_FILE:fbsched_cli>" TIMEOUT 600)
endif()
