# Scenario reports and plots: scripts/plot_run (no .py suffix, so not in the scripts/*.py glob)
# installed next to scripts/aerial_phri_plots.py, which it imports; rostests test/ros/report/*.test.
catkin_install_python(PROGRAMS scripts/plot_run DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB REPORT_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/report/*.test)
  foreach(report_rostest ${REPORT_ROSTESTS})
    add_rostest(${report_rostest} DEPENDENCIES aerial_phri_recorder_nodelets aerial_phri_control_nodelets
                aerial_phri_sim_nodelets aerial_phri_estimation_nodelets aerial_phri_interaction_nodelets)
  endforeach()
endif()
