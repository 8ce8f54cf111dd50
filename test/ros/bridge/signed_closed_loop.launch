<launch>
  <!-- The closed loop of bridge_closed_loop.test with MAVLink 2 signing on the bridge: started by
       bridge_wire_signing_test.py (test_3) once it has written the key file (mode 0600), so not a
       .test of its own. controller -> mavlink_bridge (signs; requires signed frames) -> UDP ->
       signing_relay.py (pymavlink: checks the bridge's signatures; signs the board's frames) ->
       board_emulator -> multirotor_sim, and back. Lockstep, as bridge_closed_loop.test. -->
  <arg name="key_file"/>
  <node pkg="aerial_phri" type="multirotor_sim" name="sim" output="screen" required="true">
    <param name="noise" value="true"/>
    <param name="lockstep" value="true"/>
    <!-- The relay (Python) may start seconds after the rest on a loaded machine: the first state's
         round trip then waits for it (republished each lockstep_timeout, 1 s), up to 30 times. -->
    <param name="max_missed_answers" value="30"/>
    <rosparam subst_value="true">
      vehicles:
        - name: sim_hex
          urdf: $(find aerial_phri)/urdf/hexarotor_tilted.urdf
          initial_position: [0.0, 0.0, 0.0]
          participants: [{name: board, topic: motor_speed/command, node: /board_emulator, required: true}]
    </rosparam>
  </node>
  <node pkg="aerial_phri" type="board_emulator" name="board_emulator" output="screen" required="true">
    <rosparam>
      sim_ns: sim_hex
      udp: {bind_port: 24683, remote_port: 24663}
      motor_map: [1, 0, 3, 2, 5, 4]
      thrust_curve: {omega_max: 754.0, model_factor: 0.6}
    </rosparam>
  </node>
  <node pkg="aerial_phri" type="mavlink_python" name="signing_relay" output="screen" required="true"
        args="$(find aerial_phri)/test/ros/bridge/signing_relay.py $(arg key_file) 24662 24642 24663 24683"/>
  <include file="$(find aerial_phri)/launch/mavlink_bridge.launch">
    <arg name="ns" value="hex"/>
    <arg name="config" value="$(find aerial_phri)/test/ros/bridge/closed_loop_bridge.yaml"/>
    <arg name="bind_port" value="24642"/>
    <arg name="remote_port" value="24662"/>
    <arg name="signing_key_file" value="$(arg key_file)"/>
    <arg name="timeline_file" value="$(find aerial_phri)/test/ros/control/timeline_hover.yaml"/>
    <arg name="model_scale" value="0.9"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="manager" value="signed_board_manager"/>
  </include>
</launch>
