cmake_minimum_required(VERSION 3.16)
project(aerial_phri CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Sanitizer builds (docs/testing.md; scripts/test.sh --sanitize=address|thread builds into build_asan/ or
# build_tsan/): every target of the tree, core included, gets the flags. The optimisation level comes
# after the build type's -O3, so it wins: ASan + UBSan at -O0 (nothing optimised away; half the
# compile CPU of -O1 on the Eigen-heavy files, 4.2 s against 8.1 s for wrench_observer.cpp), TSan at
# -O1 as its documentation advises (at -O0 every local goes through instrumented memory). The
# tests run in lockstep, so slower code only takes longer. -g1 keeps line tables for the reports.
# EIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen must not keep its own alignment offset around an intercepted
# malloc, or ASan reports false heap overflows against the uninstrumented Debian libraries.
set(AERIAL_PHRI_SANITIZE "" CACHE STRING "Sanitizer build: empty, address (ASan + UBSan) or thread (TSan)")
if(AERIAL_PHRI_SANITIZE STREQUAL "address")
  set(AERIAL_PHRI_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  set(sanitize_opt -O0)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
elseif(AERIAL_PHRI_SANITIZE STREQUAL "thread")
  set(AERIAL_PHRI_SANITIZE_FLAGS -fsanitize=thread)
  set(sanitize_opt -O1)
  # Our libraries emit boost's inline reference counting (sp_counted_base::release) out of line;
  # this binds their own calls to their own instrumented copy, not to the first copy the dynamic
  # linker finds. It cannot change roscpp's calls, which Debian's nodelet manager executable
  # would take to its uninstrumented copy: that is why the TSan build runs its own manager
  # (cmake/sanitize_manager.cmake).
  add_link_options(-Wl,-Bsymbolic-functions)
elseif(NOT AERIAL_PHRI_SANITIZE STREQUAL "")
  message(FATAL_ERROR "AERIAL_PHRI_SANITIZE must be empty, address or thread (got '${AERIAL_PHRI_SANITIZE}')")
endif()
if(AERIAL_PHRI_SANITIZE_FLAGS)
  add_compile_options(${AERIAL_PHRI_SANITIZE_FLAGS} -fno-omit-frame-pointer ${sanitize_opt} -g1)
  add_link_options(${AERIAL_PHRI_SANITIZE_FLAGS})
endif()

# find_package(catkin) snapshots the devel space's environment (setup_cached.sh) and puts the
# devel Python path on PYTHONPATH only if that directory already exists; the generated message
# modules appear there later, at build time. Create it first, or a fresh build's rostests (and
# the rostopic they start) cannot import aerial_phri.msg.
if(DEFINED CATKIN_DEVEL_PREFIX)
  file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages)
else()
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/devel/lib/python3/dist-packages)
endif()
set(ROS_DEPS roscpp nodelet pluginlib std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs
    trajectory_msgs rosgraph_msgs tf2 tf2_ros tf2_eigen tf2_geometry_msgs rosbag topic_tools
    dynamic_reconfigure)
find_package(catkin REQUIRED COMPONENTS message_generation ${ROS_DEPS})
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)

# The Python API's pure-Python part (setup.py, python/aerial_phri/) merges with the generated
# aerial_phri.msg / aerial_phri.cfg: catkin requires this before generate_messages (cmake/python.cmake).
catkin_python_setup()

add_message_files(FILES RotorSpeeds.msg Push.msg AppliedPush.msg AttitudeThrust.msg ControllerStatus.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# Live tuning (docs/live_tuning.md): cfg/*.cfg read their ranges from the one table the start-up
# validation includes, include/aerial_phri/common/live_param_table.h (regenerated when it changes).
set(LIVE_CFGS Admittance WrenchObserver ControllerCascadedPid ControllerGeometric
    ControllerFeedbackLinearization ControllerSuperTwisting)
foreach(cfg ${LIVE_CFGS})
  list(APPEND LIVE_CFG_FILES cfg/${cfg}.cfg)
endforeach()
generate_dynamic_reconfigure_options(${LIVE_CFG_FILES})
foreach(cfg ${LIVE_CFGS})
  add_custom_command(OUTPUT ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_INCLUDE_DESTINATION}/${cfg}Config.h APPEND
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/aerial_phri/common/live_param_table.h
            ${CMAKE_CURRENT_SOURCE_DIR}/cfg/live_param_table.py)
endforeach()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES aerial_phri_core
  CATKIN_DEPENDS message_runtime ${ROS_DEPS}
)

# Sanitizer builds: the nodelet manager (Debian's, not instrumented) must start with the sanitizer
# runtime preloaded; this workspace's lib/nodelet/ holds a wrapper that does it (the manager's two
# helper scripts linked beside it, since the first workspace holding lib/nodelet is the only one searched).
if(AERIAL_PHRI_SANITIZE_FLAGS)
  if(AERIAL_PHRI_SANITIZE STREQUAL "address")
    set(sanitize_runtime_names libasan.so libubsan.so)
  else()
    set(sanitize_runtime_names libtsan.so)
  endif()
  set(AERIAL_PHRI_SANITIZE_RUNTIME "")
  foreach(runtime_name ${sanitize_runtime_names})
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime_name}
      OUTPUT_VARIABLE runtime_path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${runtime_path}" OR NOT EXISTS "${runtime_path}")
      message(FATAL_ERROR "AERIAL_PHRI_SANITIZE=${AERIAL_PHRI_SANITIZE}: ${runtime_name} not found (got '${runtime_path}')")
    endif()
    list(APPEND AERIAL_PHRI_SANITIZE_RUNTIME ${runtime_path})
  endforeach()
  string(REPLACE ";" ":" AERIAL_PHRI_SANITIZE_RUNTIME "${AERIAL_PHRI_SANITIZE_RUNTIME}")
  configure_file(cmake/sanitize_nodelet.sh.in ${CMAKE_BINARY_DIR}/sanitize/nodelet @ONLY)
  file(COPY ${CMAKE_BINARY_DIR}/sanitize/nodelet DESTINATION ${CATKIN_DEVEL_PREFIX}/lib/nodelet
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/sanitize/nodelet DESTINATION lib/nodelet)
  foreach(helper list_nodelets declared_nodelets)
    file(CREATE_LINK /usr/lib/nodelet/${helper} ${CATKIN_DEVEL_PREFIX}/lib/nodelet/${helper} SYMBOLIC)
    install(PROGRAMS /usr/lib/nodelet/${helper} DESTINATION lib/nodelet)
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# Core: pure C++/Eigen (+ urdfdom/tinyxml2 for loading). It sees no ROS include directory, so a
# ROS header in the core fails to compile rather than slipping in.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS src/core/*/*.cpp)
add_library(aerial_phri_core ${CORE_SOURCES})
target_include_directories(aerial_phri_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> ${urdfdom_INCLUDE_DIRS})
target_link_libraries(aerial_phri_core PUBLIC Eigen3::Eigen ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
set_target_properties(aerial_phri_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Command-line tools (core only).
add_executable(aerial_phri_info src/tools/aerial_phri_info.cpp)
target_link_libraries(aerial_phri_info aerial_phri_core)

# ---------------------------------------------------------------------------------------------
# ROS side: nodes, nodelets, rostests and benchmarks, one cmake/<area>.cmake per area
# (sim, controller, ...), each adding its own targets. They see the catkin include directories;
# the core above does not.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
# src/nodes/<node>/ includes the shared node code as "lockstep/..." and "common/...".
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/src/nodes)
file(GLOB AREA_CMAKE_FILES CONFIGURE_DEPENDS cmake/*.cmake)
list(SORT AREA_CMAKE_FILES)
foreach(area_file ${AREA_CMAKE_FILES})
  include(${area_file})
endforeach()

install(TARGETS aerial_phri_core aerial_phri_info
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
foreach(share_dir urdf config launch rviz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${share_dir})
    install(DIRECTORY ${share_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()
file(GLOB PY_SCRIPTS CONFIGURE_DEPENDS scripts/*.py)
catkin_install_python(PROGRAMS ${PY_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests: every test/unit/*_test.cpp is its own gtest binary on the core.
if(CATKIN_ENABLE_TESTING)
  file(GLOB UNIT_TESTS CONFIGURE_DEPENDS test/unit/*_test.cpp)
  foreach(test_src ${UNIT_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    catkin_add_gtest(${test_name} ${test_src}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${test_name} aerial_phri_core gtest_main)
    target_compile_definitions(${test_name} PRIVATE
      AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      AERIAL_PHRI_INFO_BIN="$<TARGET_FILE:aerial_phri_info>")
    add_dependencies(${test_name} aerial_phri_info)
  endforeach()
endif()

install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
