# push_teleop (push by hand: keyboard and rviz interactive marker, docs/push_teleop.md): the
# script (no .py suffix, so `rosrun aerial_phri push_teleop`; not in the scripts/*.py glob), its
# rostests test/ros/teleop/*.test and the plain Python test of the plots' push shading.
catkin_install_python(PROGRAMS scripts/push_teleop DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB TELEOP_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/teleop/*.test)
  foreach(teleop_rostest ${TELEOP_ROSTESTS})
    add_rostest(${teleop_rostest} DEPENDENCIES multirotor_sim aerial_phri_sim_nodelets aerial_phri_control_nodelets
                aerial_phri_estimation_nodelets aerial_phri_interaction_nodelets aerial_phri_recorder_nodelets)
  endforeach()
  # No ROS: aerial_phri_plots' push spans from push/applied and run_info; push_teleop's push logic.
  add_test(NAME teleop_push_spans
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/teleop/push_spans_test.py)
endif()
