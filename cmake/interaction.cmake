# Interaction (issue "Feel and yield"): the admittance node + nodelet (core in
# src/core/interaction/, globbed into aerial_phri_core), its rostests and its benchmark.
add_library(aerial_phri_interaction_nodes src/nodes/admittance/admittance_shaper.cpp
  src/nodes/virtual_environment/virtual_environment_server.cpp)
target_link_libraries(aerial_phri_interaction_nodes PUBLIC aerial_phri_ros aerial_phri_core ${catkin_LIBRARIES})
add_dependencies(aerial_phri_interaction_nodes ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
set_target_properties(aerial_phri_interaction_nodes PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(admittance_node src/nodes/admittance/admittance_node.cpp)
set_target_properties(admittance_node PROPERTIES OUTPUT_NAME admittance)
target_link_libraries(admittance_node aerial_phri_interaction_nodes)

# The flying haptic interface's virtual environment (docs/haptics.md).
add_executable(virtual_environment_node src/nodes/virtual_environment/virtual_environment_node.cpp)
set_target_properties(virtual_environment_node PROPERTIES OUTPUT_NAME virtual_environment)
target_link_libraries(virtual_environment_node aerial_phri_interaction_nodes)

# nodelet_plugins.xml: lib/libaerial_phri_interaction_nodelets, aerial_phri::AdmittanceNodelet,
# aerial_phri::VirtualEnvironmentNodelet.
add_library(aerial_phri_interaction_nodelets src/nodes/admittance/admittance_nodelet.cpp
  src/nodes/virtual_environment/virtual_environment_nodelet.cpp)
target_link_libraries(aerial_phri_interaction_nodelets aerial_phri_interaction_nodes)

install(TARGETS aerial_phri_interaction_nodes aerial_phri_interaction_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS admittance_node virtual_environment_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Benchmark: one admittance update (printed, not asserted).
add_executable(admittance_benchmark bench/admittance_benchmark.cpp)
target_link_libraries(admittance_benchmark aerial_phri_core)

# rostests (test/ros/interaction/*.test): the interaction flights in lockstep.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB INTERACTION_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/interaction/*.test)
  foreach(interaction_rostest ${INTERACTION_ROSTESTS})
    add_rostest(${interaction_rostest} DEPENDENCIES admittance_node aerial_phri_interaction_nodelets)
  endforeach()
endif()

# rostests (test/ros/haptic/*.test): the flying haptic interface in lockstep.
if(CATKIN_ENABLE_TESTING)
  file(GLOB HAPTIC_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/haptic/*.test)
  foreach(haptic_rostest ${HAPTIC_ROSTESTS})
    add_rostest(${haptic_rostest} DEPENDENCIES virtual_environment_node aerial_phri_interaction_nodelets)
  endforeach()
endif()
