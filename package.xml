<?xml version="1.0"?>
<package format="2">
  <name>aerial_phri</name>
  <version>0.1.0</version>
  <description>
    Real-time flight control for physical human-UAV interaction and flying haptic interfaces:
    multirotor models from URDF, an ODE simulator, wrench observer, admittance shaping and
    quadrotor / fully-actuated hexarotor controllers, with a ROS 1 interface.
  </description>
  <maintainer email="dev@aerial-phri.invalid">aerial_phri developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>urdfdom</build_depend>
  <build_depend>tinyxml2</build_depend>
  <build_depend>libode-dev</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <test_depend>python3-pytest</test_depend>
  <exec_depend>python3-numpy</exec_depend>
  <depend>yaml-cpp</depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>dynamic_reconfigure</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>interactive_markers</exec_depend>  <!-- push_teleop's rviz marker (python3-interactive-markers) -->

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
