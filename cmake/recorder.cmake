# Lockstep recorder: the lockstep_recorder node + nodelet (lib/libaerial_phri_recorder_nodelets,
# class aerial_phri::LockstepRecorderNodelet), rosbag C++ API from Debian (librosbag-dev), and its
# rostests (test/ros/recorder/*.test).
add_library(aerial_phri_recorder_nodes src/nodes/recorder/lockstep_recorder.cpp)
target_link_libraries(aerial_phri_recorder_nodes PUBLIC aerial_phri_inline_executor ${catkin_LIBRARIES})
set_target_properties(aerial_phri_recorder_nodes PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(lockstep_recorder_node src/nodes/recorder/lockstep_recorder_node.cpp)
set_target_properties(lockstep_recorder_node PROPERTIES OUTPUT_NAME lockstep_recorder)
target_link_libraries(lockstep_recorder_node aerial_phri_recorder_nodes)

add_library(aerial_phri_recorder_nodelets src/nodes/recorder/lockstep_recorder_nodelet.cpp)
target_link_libraries(aerial_phri_recorder_nodelets aerial_phri_recorder_nodes)

install(TARGETS aerial_phri_recorder_nodes aerial_phri_recorder_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS lockstep_recorder_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB RECORDER_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/recorder/*.test)
  foreach(recorder_rostest ${RECORDER_ROSTESTS})
    add_rostest(${recorder_rostest} DEPENDENCIES aerial_phri_recorder_nodelets aerial_phri_control_nodelets
                aerial_phri_sim_nodelets)
  endforeach()
endif()
