<!-- Every nodelet of the package. Each area adds its <library> block. -->
<class_libraries>
  <library path="lib/libaerial_phri_control_nodelets">
    <class name="aerial_phri/multirotor_controller" type="aerial_phri::MultirotorControllerNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Any flight-control law + allocator, lockstep participant (issue 4).</description>
    </class>
    <class name="aerial_phri/trajectory" type="aerial_phri::TrajectoryNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Plays a timeline into reference/nominal, lockstep participant (issue 4).</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_sim_nodelets">
    <class name="aerial_phri/multirotor_sim" type="aerial_phri::MultirotorSimNodelet" base_class_type="nodelet::Nodelet">
      <description>ODE multirotor simulator (lockstep or real time), see src/nodes/simulator/multirotor_sim.h.</description>
    </class>
    <class name="aerial_phri/sim_trivial_responder" type="aerial_phri::SimTrivialResponder" base_class_type="nodelet::Nodelet">
      <description>Benchmark participant: answers each odometry with a constant rotor command.</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_estimation_nodelets">
    <class name="aerial_phri/wrench_observer" type="aerial_phri::WrenchObserverNodelet" base_class_type="nodelet::Nodelet">
      <description>External wrench estimate (momentum observer or acceleration-based), lockstep participant.</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_interaction_nodelets">
    <class name="aerial_phri/admittance" type="aerial_phri::AdmittanceNodelet" base_class_type="nodelet::Nodelet">
      <description>Admittance reference shaper: reference/nominal + wrench/estimate -> reference, lockstep participant.</description>
    </class>
    <class name="aerial_phri/virtual_environment" type="aerial_phri::VirtualEnvironmentNodelet" base_class_type="nodelet::Nodelet">
      <description>Flying haptic interface: handle pose (odometry) -> haptic/wrench_desired (walls, 6-DoF spring, viscous field), lockstep participant.</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_bridge_nodelets">
    <class name="aerial_phri/mavlink_bridge" type="aerial_phri::MavlinkBridgeNodelet" base_class_type="nodelet::Nodelet">
      <description>MAVLink 2 flight-board bridge: the vehicle side of the topic contract over serial or UDP.</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_recorder_nodelets">
    <class name="aerial_phri/lockstep_recorder" type="aerial_phri::LockstepRecorderNodelet" base_class_type="nodelet::Nodelet">
      <description>Writes chosen topics to a rosbag as an optional lockstep participant: nothing is lost at any speed.</description>
    </class>
  </library>
  <library path="lib/libaerial_phri_test_nodelets">
    <class name="aerial_phri/plain_subscriber_probe" type="aerial_phri_test::PlainSubscriberProbe" base_class_type="nodelet::Nodelet">
      <description>Test only (test/ros/executor/plain_subscriber.test): plain ros::Subscribers on lockstep topics in the simulator's manager.</description>
    </class>
  </library>
</class_libraries>
