# Simulator (issue 3): ODE world library (no ROS), the multirotor_sim node + nodelet, rostests and
# the benchmark. Included by the top CMakeLists.txt (cmake/*.cmake).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

# Core-side simulator: Eigen + libode + core, no ROS include directory (like the core).
file(GLOB SIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
add_library(aerial_phri_sim ${SIM_CORE_SOURCES})
target_link_libraries(aerial_phri_sim PUBLIC aerial_phri_core PkgConfig::ODE)
set_target_properties(aerial_phri_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS aerial_phri_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# test/unit/sim_*_test.cpp are made gtest binaries by the top CMakeLists after this file is
# included (linked to the core only): link them to the simulator library once they exist.
function(aerial_phri_link_sim_unit_tests)
  file(GLOB sim_unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/sim_*_test.cpp)
  foreach(test_src ${sim_unit_tests})
    get_filename_component(test_name ${test_src} NAME_WE)
    if(TARGET ${test_name})
      target_link_libraries(${test_name} aerial_phri_sim)
    endif()
  endforeach()
endfunction()
if(CATKIN_ENABLE_TESTING)
  cmake_language(DEFER CALL aerial_phri_link_sim_unit_tests)
endif()

# ---------------------------------------------------------------------------------------------
# ROS wrapper: the multirotor_sim node and nodelet (same class), and the benchmark's responder.
add_library(aerial_phri_sim_node_lib STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_inputs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/publisher_watch.cpp)
target_link_libraries(aerial_phri_sim_node_lib PUBLIC aerial_phri_sim aerial_phri_ros ${catkin_LIBRARIES})
set_target_properties(aerial_phri_sim_node_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(aerial_phri_sim_node_lib ${PROJECT_NAME}_generate_messages_cpp)

add_executable(multirotor_sim ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_node.cpp)
target_link_libraries(multirotor_sim aerial_phri_sim_node_lib)

add_library(aerial_phri_sim_nodelets
  ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_nodelet.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bench/sim_trivial_responder.cpp)
target_link_libraries(aerial_phri_sim_nodelets aerial_phri_sim_node_lib)
add_dependencies(aerial_phri_sim_nodelets ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS multirotor_sim aerial_phri_sim_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/bench/sim_benchmark.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# rostests (each starts its own master): test/ros/sim/*.test, lockstep + sim time.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB SIM_ROSTESTS CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/sim/*.test)
  foreach(sim_rostest ${SIM_ROSTESTS})
    add_rostest(${sim_rostest} DEPENDENCIES multirotor_sim aerial_phri_sim_nodelets)
  endforeach()
endif()

# Google Benchmark of one physics step (bench/, not a test; prints figures).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(sim_world_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/bench/sim_world_benchmark.cpp)
  target_link_libraries(sim_world_benchmark aerial_phri_sim benchmark::benchmark)
  target_compile_definitions(sim_world_benchmark PRIVATE AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
