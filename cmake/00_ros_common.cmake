# Message <-> Eigen conversions (include/aerial_phri/ros/, src/ros/): the only ROS code next to the
# core, shared by every node. Built once all areas have added their sources.
file(GLOB ROS_COMMON_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
if(ROS_COMMON_SOURCES)
  add_library(aerial_phri_ros ${ROS_COMMON_SOURCES})
  target_include_directories(aerial_phri_ros PUBLIC include ${catkin_INCLUDE_DIRS})
  target_link_libraries(aerial_phri_ros PUBLIC aerial_phri_core ${catkin_LIBRARIES})
  add_dependencies(aerial_phri_ros ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS aerial_phri_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# The inline lockstep executor's registry (src/nodes/lockstep/inline_executor.*, docs/executor.md): one
# shared library, so every nodelet library of a manager process sees the same registry.
add_library(aerial_phri_inline_executor SHARED src/nodes/lockstep/inline_executor.cpp src/nodes/lockstep/lockstep_topic.cpp)
target_include_directories(aerial_phri_inline_executor PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(aerial_phri_inline_executor PUBLIC ${catkin_LIBRARIES})
install(TARGETS aerial_phri_inline_executor
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
if(TARGET aerial_phri_ros)
  target_link_libraries(aerial_phri_ros PUBLIC aerial_phri_inline_executor)
endif()
