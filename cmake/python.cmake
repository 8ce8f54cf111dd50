# Python API (issue 20, docs/python.md): `import aerial_phri` = the pure-Python package python/aerial_phri/
# (merged by catkin_python_setup() with the generated aerial_phri.msg / aerial_phri.cfg, setup.py) plus
# the compiled module aerial_phri/_core*.so built here with Debian's pybind11 over the core and the
# batch runner. ROS-free like the batch library: the module sees no catkin include directory.
# ROS Python is /usr/bin/python3 (scripts/build.sh passes -DPYTHON_EXECUTABLE=/usr/bin/python3).
# Another area found Python3 with the interpreter only; pybind11 then uses FindPython's tools, which
# need the module development files too (python3-dev).
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python3_Development.Module_FOUND)
  message(WARNING "aerial_phri: Python 3 headers not found (apt install python3-dev): no Python API")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "aerial_phri: pybind11 not found (apt install pybind11-dev): no Python API (aerial_phri._core)")
  return()
endif()

file(GLOB PYTHON_MODULE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/python/*.cpp)
# NO_EXTRAS: no LTO (the 2-core machine) and no strip; hidden visibility is set below instead.
pybind11_add_module(aerial_phri_python MODULE NO_EXTRAS ${PYTHON_MODULE_SOURCES})
set_property(TARGET aerial_phri_python PROPERTY INCLUDE_DIRECTORIES "")
# The static batch library goes into a shared object: it must be position independent.
set_target_properties(aerial_phri_batch_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(aerial_phri_python PRIVATE aerial_phri_batch_lib)
target_compile_definitions(aerial_phri_python PRIVATE AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# devel: next to the generated messages, so `import aerial_phri._core` works from the devel space;
# install: the same relative place, with an RPATH to the package's libraries (lib/).
set(AERIAL_PHRI_PY_DEVEL_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
set_target_properties(aerial_phri_python PROPERTIES
  OUTPUT_NAME _core
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${AERIAL_PHRI_PY_DEVEL_DIR}
  INSTALL_RPATH "$ORIGIN/../../..;$ORIGIN/../../../aerial_phri")
install(TARGETS aerial_phri_python LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

# pytest (test/python/): one ctest test, so `colcon test` (scripts/test.sh) runs it and a failure fails
# the suite. It imports the package from the devel space (catkin's env.sh: PYTHONPATH, LD_LIBRARY_PATH)
# and runs aerial_phri_batch from there to compare.
if(CATKIN_ENABLE_TESTING)
  set(AERIAL_PHRI_TEST_PYTHON /usr/bin/python3)
  if(AERIAL_PHRI_SANITIZE_RUNTIME)
    # A sanitizer build: the interpreter needs the runtime preloaded (cmake/sanitize_python3.sh.in).
    configure_file(cmake/sanitize_python3.sh.in ${CMAKE_BINARY_DIR}/sanitize/python3 @ONLY
      FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(AERIAL_PHRI_TEST_PYTHON ${CMAKE_BINARY_DIR}/sanitize/python3)
  endif()
  add_test(NAME python_api
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh ${AERIAL_PHRI_TEST_PYTHON} -m pytest -q -p no:cacheprovider
            --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-python_api.xml
            ${CMAKE_CURRENT_SOURCE_DIR}/test/python
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # A hang guard in wall time. Instrumented code runs several times slower: scaled like the
  # rostests' limits (scripts/test_sanitize.sh: 4 for address, 8 for thread). Under ASan the
  # pytest run passed 86 % of its tests in the first 600 s.
  set(python_api_timeout 600)
  if(AERIAL_PHRI_SANITIZE STREQUAL "address")
    set(python_api_timeout 2400)
  elseif(AERIAL_PHRI_SANITIZE STREQUAL "thread")
    set(python_api_timeout 4800)
  endif()
  set_tests_properties(python_api PROPERTIES TIMEOUT ${python_api_timeout}
    ENVIRONMENT "AERIAL_PHRI_BATCH_BIN=$<TARGET_FILE:aerial_phri_batch>;PYTHONDONTWRITEBYTECODE=1")
endif()
