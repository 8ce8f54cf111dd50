# Batch runner (issue 11): aerial_phri_batch runs a scenario of the lockstep stack on the core
# classes and the ODE world without ROS (src/tools/batch/, docs/batch.md). It sees no ROS include
# directory: the include_directories(SYSTEM catkin) of the top CMakeLists would leak in, so the
# target drops them.
add_executable(aerial_phri_batch
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/batch_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/lockstep_participants.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/batch/push_trial.cpp)
set_property(TARGET aerial_phri_batch PROPERTY INCLUDE_DIRECTORIES "")
find_package(Threads REQUIRED)
target_link_libraries(aerial_phri_batch aerial_phri_sim Threads::Threads)  # yaml-cpp comes with the core
target_compile_definitions(aerial_phri_batch PRIVATE AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS aerial_phri_batch RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The reproduction rostest: the ROS run of the main job's scenario vs aerial_phri_batch.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB BATCH_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/batch/*.test)
  foreach(batch_rostest ${BATCH_ROSTESTS})
    add_rostest(${batch_rostest} DEPENDENCIES aerial_phri_batch aerial_phri_recorder_nodelets
                aerial_phri_control_nodelets aerial_phri_sim_nodelets aerial_phri_estimation_nodelets
                aerial_phri_interaction_nodelets)
  endforeach()
endif()
