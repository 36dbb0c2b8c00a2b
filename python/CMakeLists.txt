# The Python module `fbsched` (issue 14): pybind11 bindings of the same library, built into build/python/
# (PYTHONPATH=build/python python3 -c "import fbsched") and installed into Python's site-packages.
# Debian's interpreter (the one python3-numpy and pybind11-dev are for), not one first in PATH (pyenv).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
set(Python_EXECUTABLE ${Python3_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_NumPy_FOUND)
  message(STATUS "pybind11 or numpy not found: the Python module is not built")
  return()
endif()
file(GLOB FBSCHED_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation (a slow link for nothing measurable here).
pybind11_add_module(fbsched_python NO_EXTRAS ${FBSCHED_PY_SOURCES})
set_target_properties(fbsched_python PROPERTIES OUTPUT_NAME fbsched LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(fbsched_python PRIVATE fbsched::fbsched)
# The static layer libraries go into a shared object: built position-independent (CMakeLists.txt).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE FBSCHED_PY_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS fbsched_python LIBRARY DESTINATION ${FBSCHED_PY_SITE})
set(FBSCHED_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(FBSCHED_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
