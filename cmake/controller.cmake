# Trajectory generator and multirotor controller (issue 4): yaml-cpp for the timeline format,
# the trajectory and multirotor_controller nodes + nodelets, and their rostests.
#
# Timelines are parsed by the core with yaml-cpp (not loaded as rosparams) so the shipped
# timelines are unit-tested without ROS and a node needs only a file path.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp)
  target_link_libraries(aerial_phri_core PUBLIC yaml-cpp)
else()
  target_include_directories(aerial_phri_core PUBLIC ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(aerial_phri_core PUBLIC ${YAML_CPP_LIBRARIES})
endif()

# ---------------------------------------------------------------------------------------------
# Node classes (shared by the executables and the nodelets). The controller needs the laws'
# implementations (src/core/control/, issue 4's core side).
set(CONTROL_NODE_SOURCES src/nodes/trajectory/trajectory_player.cpp)
set(CONTROL_NODELET_SOURCES src/nodes/trajectory/trajectory_nodelet.cpp)
set(AERIAL_PHRI_HAVE_LAWS FALSE)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/control/controller_factory.cpp)
  set(AERIAL_PHRI_HAVE_LAWS TRUE)
  list(APPEND CONTROL_NODE_SOURCES src/nodes/controller/multirotor_controller.cpp
       src/nodes/controller/multirotor_controller_setup.cpp src/nodes/controller/multirotor_controller_lifecycle.cpp
       src/nodes/controller/multirotor_controller_haptic.cpp src/nodes/controller/controller_live_tuning.cpp)
  list(APPEND CONTROL_NODELET_SOURCES src/nodes/controller/multirotor_controller_nodelet.cpp)
endif()
add_library(aerial_phri_control_nodes ${CONTROL_NODE_SOURCES})
target_link_libraries(aerial_phri_control_nodes PUBLIC aerial_phri_ros aerial_phri_core ${catkin_LIBRARIES})
add_dependencies(aerial_phri_control_nodes ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
set_target_properties(aerial_phri_control_nodes PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(CONTROL_EXECUTABLES trajectory_node)
if(AERIAL_PHRI_HAVE_LAWS)
  add_executable(multirotor_controller_node src/nodes/controller/multirotor_controller_node.cpp)
  set_target_properties(multirotor_controller_node PROPERTIES OUTPUT_NAME multirotor_controller)
  target_link_libraries(multirotor_controller_node aerial_phri_control_nodes)
  list(APPEND CONTROL_EXECUTABLES multirotor_controller_node)
endif()

add_executable(trajectory_node src/nodes/trajectory/trajectory_node.cpp)
set_target_properties(trajectory_node PROPERTIES OUTPUT_NAME trajectory)
target_link_libraries(trajectory_node aerial_phri_control_nodes)

# Both nodelets in one plugin library (nodelet_plugins.xml: lib/libaerial_phri_control_nodelets).
add_library(aerial_phri_control_nodelets ${CONTROL_NODELET_SOURCES})
target_link_libraries(aerial_phri_control_nodelets aerial_phri_control_nodes)

install(TARGETS aerial_phri_control_nodes aerial_phri_control_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS ${CONTROL_EXECUTABLES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Message conversions (aerial_phri_ros): a plain gtest, no master.
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(reference_conversions_test test/ros/control/reference_conversions_test.cpp)
  target_link_libraries(reference_conversions_test aerial_phri_ros gtest_main)
endif()

# ---------------------------------------------------------------------------------------------
# rostests (test/ros/control/*.test): each flies a scenario in lockstep against multirotor_sim
# with its own master; checks and limits in test/ros/control/flight_test.py.
if(CATKIN_ENABLE_TESTING AND AERIAL_PHRI_HAVE_LAWS AND
   EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_node.cpp)
  find_package(rostest REQUIRED)
  file(GLOB CONTROL_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/control/*.test)
  foreach(control_rostest ${CONTROL_ROSTESTS})
    add_rostest(${control_rostest} DEPENDENCIES multirotor_controller_node trajectory_node)
  endforeach()
endif()
