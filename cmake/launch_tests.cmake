# Tests of the shipped launch files (test/ros/launch/): argument validation (one ctest per case:
# plain roslaunch must exit non-zero and list the valid values), the value lists against urdf/
# and config/, every launch file parsing with its defaults, parameters not leaking between two
# launches on one master, every rviz config opening under Xvfb, and a rostest per launch file
# (headless, lockstep, checking its scenario's own numbers).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(LAUNCH_TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/launch)
  set(LAUNCH_ARG_CASES bad_vehicle_sim bad_vehicle_push bad_vehicle_interaction bad_law
      quad_fully_actuated_law hex_quadrotor_law bad_rotors bad_observer bad_timeline bad_boolean
      bad_number bad_transport bad_quad_slot bad_executor inline_realtime bad_realtime bad_real_time_factor
      bad_ns_absolute bad_ns_name bad_ns_haptic bad_session)
  foreach(case ${LAUNCH_ARG_CASES})
    add_test(NAME launch_args_${case}
      COMMAND ${CATKIN_ENV} /usr/bin/python3 ${LAUNCH_TEST_DIR}/launch_args_test.py ${case})
    set_tests_properties(launch_args_${case} PROPERTIES TIMEOUT 90)
  endforeach()
  add_test(NAME launch_args_lists
    COMMAND ${CATKIN_ENV} /usr/bin/python3 ${LAUNCH_TEST_DIR}/launch_args_test.py lists ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME launch_args_defaults
    COMMAND ${CATKIN_ENV} /usr/bin/python3 ${LAUNCH_TEST_DIR}/launch_args_test.py defaults ${CMAKE_CURRENT_SOURCE_DIR})
  # scripts/run_scenario.sh (a failed scenario prints roslaunch's error; a good one ends quietly)
  # and scripts/screenshot_rviz.sh's output path (test/ros/launch/scripts_test.py)
  foreach(case run_scenario_error run_scenario_clean screenshot_paths)
    add_test(NAME launch_scripts_${case}
      COMMAND ${CATKIN_ENV} /usr/bin/python3 ${LAUNCH_TEST_DIR}/scripts_test.py ${case} ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(launch_scripts_${case} PROPERTIES TIMEOUT 400)
  endforeach()
  add_test(NAME launch_rviz_configs
    COMMAND ${CATKIN_ENV} bash ${LAUNCH_TEST_DIR}/rviz_configs_test.sh ${CMAKE_CURRENT_SOURCE_DIR} 8)
  set_tests_properties(launch_rviz_configs PROPERTIES TIMEOUT 180)

  file(GLOB LAUNCH_ROSTESTS CONFIGURE_DEPENDS ${LAUNCH_TEST_DIR}/*.test)
  foreach(launch_rostest ${LAUNCH_ROSTESTS})
    add_rostest(${launch_rostest} DEPENDENCIES aerial_phri_sim_nodelets aerial_phri_control_nodelets
                aerial_phri_estimation_nodelets aerial_phri_interaction_nodelets)
  endforeach()
endif()
if(CATKIN_ENABLE_TESTING)
  add_test(NAME launch_params_leak
    COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/launch/params_leak_test.py)
  set_tests_properties(launch_params_leak PROPERTIES TIMEOUT 400)
endif()
