# Live tuning with dynamic_reconfigure (docs/live_tuning.md): the .cfg files are generated in
# CMakeLists.txt (before catkin_package, as generate_dynamic_reconfigure_options requires) from
# the one range table, include/aerial_phri/common/live_param_table.h. Here: the test that the
# served ranges and the YAML validation agree (a gtest on the generated descriptions, no master),
# and the rostests test/ros/tuning/*.test (valid / refused changes, mid-run determinism).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(live_ranges_agree_test test/ros/tuning/live_ranges_agree_test.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(live_ranges_agree_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes)
  target_link_libraries(live_ranges_agree_test aerial_phri_control_nodes aerial_phri_core ${catkin_LIBRARIES} gtest_main)
  add_dependencies(live_ranges_agree_test ${PROJECT_NAME}_gencfg)
  file(GLOB TUNING_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/tuning/*.test)
  foreach(tuning_rostest ${TUNING_ROSTESTS})
    add_rostest(${tuning_rostest} DEPENDENCIES aerial_phri_sim_nodelets aerial_phri_control_nodelets
                aerial_phri_estimation_nodelets aerial_phri_interaction_nodelets)
  endforeach()
endif()
