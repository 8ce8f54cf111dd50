# Test nodelets (lib/libaerial_phri_test_nodelets, its <library> block in nodelet_plugins.xml): a
# plain-subscriber probe that stands for a user's own nodelet in the simulator's manager
# (test/ros/executor/plain_subscriber.test). Built and installed with the package, like the
# benchmark's responder, so pluginlib finds it from the install space the tests run in.
add_library(aerial_phri_test_nodelets ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/executor/plain_subscriber_probe.cpp)
target_include_directories(aerial_phri_test_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(aerial_phri_test_nodelets ${catkin_LIBRARIES})
add_dependencies(aerial_phri_test_nodelets ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS aerial_phri_test_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# Inline lockstep executor (issue 11; the registry itself is in 00_ros_common.cmake): rostests
# test/ros/executor/*.test fly the whole loop in one manager with each executor.
# (cmake/sim.cmake and recorder.cmake sort after this file: test for their sources, not targets.)
if(CATKIN_ENABLE_TESTING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_nodelet.cpp AND
   EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/control/controller_factory.cpp)
  find_package(rostest REQUIRED)
  file(GLOB EXECUTOR_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/executor/*.test)
  foreach(executor_rostest ${EXECUTOR_ROSTESTS})
    add_rostest(${executor_rostest} DEPENDENCIES aerial_phri_sim_nodelets aerial_phri_control_nodelets
                aerial_phri_estimation_nodelets aerial_phri_interaction_nodelets aerial_phri_recorder_nodelets
                aerial_phri_test_nodelets)
  endforeach()
endif()

# The direct hand-over of lockstep topics (src/nodes/lockstep/lockstep_topic.*): a gtest beside two relay
# processes (an outside subscriber and an outside publisher).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(lockstep_topic_test test/ros/lockstep_topic/lockstep_topic.test
                    test/ros/lockstep_topic/lockstep_topic_test.cpp)
  target_link_libraries(lockstep_topic_test aerial_phri_inline_executor ${catkin_LIBRARIES})
  add_dependencies(lockstep_topic_test ${PROJECT_NAME}_generate_messages_cpp)
endif()

# The registry itself, without a master: leave() while the claimer's thread runs the member's callback.
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(inline_executor_test test/ros/executor/inline_executor_test.cpp)
  target_link_libraries(inline_executor_test aerial_phri_inline_executor gtest_main)
endif()
