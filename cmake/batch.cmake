# Batch runner (issue 11): aerial_phri_batch runs a scenario of the lockstep stack on the core
# classes and the ODE world without ROS (src/tools/batch/, docs/batch.md). It sees no ROS include
# directory: the include_directories(SYSTEM catkin) of the top CMakeLists would leak in, so the
# target drops them.
find_package(Threads REQUIRED)
add_library(aerial_phri_batch_lib STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/push_trial.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/scripted_hand.cpp)
set_property(TARGET aerial_phri_batch_lib PROPERTY INCLUDE_DIRECTORIES "")
target_include_directories(aerial_phri_batch_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch)
target_link_libraries(aerial_phri_batch_lib PUBLIC aerial_phri_sim Threads::Threads)  # yaml-cpp comes with the core
add_executable(aerial_phri_batch ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_main.cpp)
set_property(TARGET aerial_phri_batch PROPERTY INCLUDE_DIRECTORIES "")
target_link_libraries(aerial_phri_batch aerial_phri_batch_lib)
target_compile_definitions(aerial_phri_batch PRIVATE AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS aerial_phri_batch RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# test/unit/batch_*_test.cpp are made gtest binaries by the top CMakeLists after this file is
# included (linked to the core only): link them to the batch library once they exist.
function(aerial_phri_link_batch_unit_tests)
  file(GLOB batch_unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/batch_*_test.cpp)
  foreach(test_src ${batch_unit_tests})
    get_filename_component(test_name ${test_src} NAME_WE)
    if(TARGET ${test_name})
      target_link_libraries(${test_name} aerial_phri_batch_lib)
    endif()
  endforeach()
endfunction()
if(CATKIN_ENABLE_TESTING)
  cmake_language(DEFER CALL aerial_phri_link_batch_unit_tests)
endif()

# The reproduction rostest: the ROS run of the main job's scenario vs aerial_phri_batch.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB BATCH_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/batch/*.test)
  list(FILTER BATCH_ROSTESTS EXCLUDE REGEX "settings_agree(_interaction)?\\.test$")  # a gtest of its own, below
  foreach(batch_rostest ${BATCH_ROSTESTS})
    add_rostest(${batch_rostest} DEPENDENCIES aerial_phri_batch aerial_phri_recorder_nodelets
                aerial_phri_control_nodelets aerial_phri_sim_nodelets aerial_phri_estimation_nodelets
                aerial_phri_interaction_nodelets)
  endforeach()
endif()

# The CLI's refusals (counts and seeds out of range, named with the valid range).
if(CATKIN_ENABLE_TESTING)
  add_test(NAME batch_cli_refuses
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/batch/batch_cli_test.py
            $<TARGET_FILE:aerial_phri_batch>)
  set_tests_properties(batch_cli_refuses PROPERTIES TIMEOUT 300)
endif()

# The nodes and the batch runner agree on every setting (issue 20): a gtest beside haptic.launch that
# reads each participant's settings from the parameter server and from the batch scenario.
if(CATKIN_ENABLE_TESTING AND TARGET aerial_phri_ros)
  add_rostest_gtest(settings_agree_test test/ros/batch/settings_agree.test test/ros/batch/settings_agree_test.cpp)
  target_link_libraries(settings_agree_test aerial_phri_batch_lib aerial_phri_ros ${catkin_LIBRARIES})
  add_dependencies(settings_agree_test aerial_phri_sim_nodelets aerial_phri_control_nodelets
                   aerial_phri_interaction_nodelets)
  # The same gtest beside flight.launch's push_interaction scenario: the observer and the admittance.
  add_rostest(test/ros/batch/settings_agree_interaction.test DEPENDENCIES settings_agree_test
              aerial_phri_estimation_nodelets)
endif()
