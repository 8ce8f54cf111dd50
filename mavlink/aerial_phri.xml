<?xml version="1.0"?>
<!--
  aerial_phri MAVLink dialect: the messages the flight-board bridge (src/bridge/) exchanges.

  Why not simply common.xml: the common.xml bundled with the pinned pymavlink (2.4.50, see
  mavlink/requirements.txt) has SET_ATTITUDE_TARGET without the `thrust_body` extension and has
  no ESC_STATUS, and mavgen refuses a dialect that redefines a message id of a file it includes.
  So this dialect includes only minimal.xml (HEARTBEAT and its enums, from pymavlink) and carries
  the subset of common.xml the bridge uses, copied field for field (names, types, array lengths,
  order, extension markers) from the upstream MAVLink definitions, message_definitions/v1.0/common.xml
  (github.com/mavlink/mavlink, commit de1e078a3a7c, 2026-07-22). The wire format is therefore the
  upstream one: the CRC extra of every message equals upstream's (checked by
  test/unit/bridge_mavlink_dialect_test.cpp: HEARTBEAT 50, ATTITUDE_QUATERNION 246,
  LOCAL_POSITION_NED 185, SET_ATTITUDE_TARGET 49, HIGHRES_IMU 93, SET_ACTUATOR_CONTROL_TARGET 168,
  ESC_STATUS 10, ODOMETRY 91, COMMAND_LONG 152, COMMAND_ACK 143). The same file is used by the pymavlink side of the tests.

  Messages of common.xml not listed here (ATTITUDE, SYS_STATUS, ...) are unknown to the bridge:
  their CRC cannot be checked, the parser reports them as bad CRC and the bridge counts them
  under `unknown_or_bad_crc` and drops them.
-->
<mavlink>
  <include>minimal.xml</include>
  <version>3</version>
  <dialect>0</dialect>
  <enums>
    <enum name="MAV_FRAME">
      <description>Coordinate frames used by MAVLink. Not all frames are supported by all commands, messages, or vehicles.

      Global frames use the following naming conventions:
      - "GLOBAL": Global coordinate frame with WGS84 latitude/longitude and altitude positive over mean sea level (MSL) by default.
        The following modifiers may be used with "GLOBAL":
        - "RELATIVE_ALT": Altitude is relative to the vehicle home position rather than MSL.
        - "TERRAIN_ALT": Altitude is relative to ground level rather than MSL.
        - "INT": Latitude/longitude (in degrees) are scaled by multiplying by 1E7.

      Local frames use the following naming conventions:
      - "LOCAL": Origin of local frame is fixed relative to earth. Unless otherwise specified this origin is the origin of the vehicle position-estimator ("EKF").
      - "BODY": Origin of local frame travels with the vehicle. NOTE, "BODY" does NOT indicate alignment of frame axis with vehicle attitude.
      - "OFFSET": Deprecated synonym for "BODY" (origin travels with the vehicle). Not to be used for new frames.

      Some deprecated frames do not follow these conventions (e.g. MAV_FRAME_BODY_NED and MAV_FRAME_BODY_OFFSET_NED).
 </description>
      <entry value="0" name="MAV_FRAME_GLOBAL">
        <description>Global (WGS84) coordinate frame + altitude relative to mean sea level (MSL).</description>
      </entry>
      <entry value="1" name="MAV_FRAME_LOCAL_NED">
        <description>NED local tangent frame (x: North, y: East, z: Down) with origin fixed relative to earth.</description>
      </entry>
      <entry value="2" name="MAV_FRAME_MISSION">
        <description>NOT a coordinate frame, indicates a mission command.</description>
      </entry>
      <entry value="3" name="MAV_FRAME_GLOBAL_RELATIVE_ALT">
        <description>
          Global (WGS84) coordinate frame + altitude relative to the home position.
        </description>
      </entry>
      <entry value="4" name="MAV_FRAME_LOCAL_ENU">
        <description>ENU local tangent frame (x: East, y: North, z: Up) with origin fixed relative to earth.</description>
      </entry>
      <entry value="5" name="MAV_FRAME_GLOBAL_INT">
        <superseded since="2024-03" replaced_by="MAV_FRAME_GLOBAL">Use MAV_FRAME_GLOBAL in COMMAND_INT (and elsewhere) as a synonymous replacement.</superseded>
        <description>Global (WGS84) coordinate frame (scaled) + altitude relative to mean sea level (MSL).</description>
      </entry>
      <entry value="6" name="MAV_FRAME_GLOBAL_RELATIVE_ALT_INT">
        <superseded since="2024-03" replaced_by="MAV_FRAME_GLOBAL_RELATIVE_ALT">Use MAV_FRAME_GLOBAL_RELATIVE_ALT in COMMAND_INT (and elsewhere) as a synonymous replacement.</superseded>
        <description>Global (WGS84) coordinate frame (scaled) + altitude relative to the home position. </description>
      </entry>
      <entry value="7" name="MAV_FRAME_LOCAL_OFFSET_NED">
        <description>NED local tangent frame (x: North, y: East, z: Down) with origin that travels with the vehicle.</description>
      </entry>
      <entry value="8" name="MAV_FRAME_BODY_NED">
        <superseded since="2019-08" replaced_by="MAV_FRAME_BODY_FRD"/>
        <description>Same as MAV_FRAME_LOCAL_NED when used to represent position values. Same as MAV_FRAME_BODY_FRD when used with velocity/acceleration values.</description>
      </entry>
      <entry value="9" name="MAV_FRAME_BODY_OFFSET_NED">
        <superseded since="2019-08" replaced_by="MAV_FRAME_BODY_FRD"/>
        <description>This is the same as MAV_FRAME_BODY_FRD.</description>
      </entry>
      <entry value="10" name="MAV_FRAME_GLOBAL_TERRAIN_ALT">
        <description>Global (WGS84) coordinate frame with AGL altitude (altitude at ground level).</description>
      </entry>
      <entry value="11" name="MAV_FRAME_GLOBAL_TERRAIN_ALT_INT">
        <superseded since="2024-03" replaced_by="MAV_FRAME_GLOBAL_TERRAIN_ALT">Use MAV_FRAME_GLOBAL_TERRAIN_ALT in COMMAND_INT (and elsewhere) as a synonymous replacement.</superseded>
        <description>Global (WGS84) coordinate frame (scaled) with AGL altitude (altitude at ground level).</description>
      </entry>
      <entry value="12" name="MAV_FRAME_BODY_FRD">
        <description>FRD local frame aligned to the vehicle's attitude (x: Forward, y: Right, z: Down) with an origin that travels with vehicle.</description>
      </entry>
      <entry value="13" name="MAV_FRAME_RESERVED_13">
        <deprecated since="2019-04" replaced_by=""/>
        <description>MAV_FRAME_BODY_FLU - Body fixed frame of reference, Z-up (x: Forward, y: Left, z: Up).</description>
      </entry>
      <entry value="14" name="MAV_FRAME_RESERVED_14">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FRD"/>
        <description>MAV_FRAME_MOCAP_NED - Odometry local coordinate frame of data given by a motion capture system, Z-down (x: North, y: East, z: Down).</description>
      </entry>
      <entry value="15" name="MAV_FRAME_RESERVED_15">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FLU"/>
        <description>MAV_FRAME_MOCAP_ENU - Odometry local coordinate frame of data given by a motion capture system, Z-up (x: East, y: North, z: Up).</description>
      </entry>
      <entry value="16" name="MAV_FRAME_RESERVED_16">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FRD"/>
        <description>MAV_FRAME_VISION_NED - Odometry local coordinate frame of data given by a vision estimation system, Z-down (x: North, y: East, z: Down).</description>
      </entry>
      <entry value="17" name="MAV_FRAME_RESERVED_17">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FLU"/>
        <description>MAV_FRAME_VISION_ENU - Odometry local coordinate frame of data given by a vision estimation system, Z-up (x: East, y: North, z: Up).</description>
      </entry>
      <entry value="18" name="MAV_FRAME_RESERVED_18">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FRD"/>
        <description>MAV_FRAME_ESTIM_NED - Odometry local coordinate frame of data given by an estimator running onboard the vehicle, Z-down (x: North, y: East, z: Down).</description>
      </entry>
      <entry value="19" name="MAV_FRAME_RESERVED_19">
        <deprecated since="2019-04" replaced_by="MAV_FRAME_LOCAL_FLU"/>
        <description>MAV_FRAME_ESTIM_ENU - Odometry local coordinate frame of data given by an estimator running onboard the vehicle, Z-up (x: East, y: North, z: Up).</description>
      </entry>
      <entry value="20" name="MAV_FRAME_LOCAL_FRD">
        <description>FRD local tangent frame (x: Forward, y: Right, z: Down) with origin fixed relative to earth. The forward axis is aligned to the front of the vehicle in the horizontal plane.</description>
      </entry>
      <entry value="21" name="MAV_FRAME_LOCAL_FLU">
        <description>FLU local tangent frame (x: Forward, y: Left, z: Up) with origin fixed relative to earth. The forward axis is aligned to the front of the vehicle in the horizontal plane.</description>
      </entry>
    </enum>
    <enum name="MAV_ESTIMATOR_TYPE">
      <description>Enumeration of estimator types</description>
      <entry value="0" name="MAV_ESTIMATOR_TYPE_UNKNOWN">
        <description>Unknown type of the estimator.</description>
      </entry>
      <entry value="1" name="MAV_ESTIMATOR_TYPE_NAIVE">
        <description>This is a naive estimator without any real covariance feedback.</description>
      </entry>
      <entry value="2" name="MAV_ESTIMATOR_TYPE_VISION">
        <description>Computer vision based estimate. Might be up to scale.</description>
      </entry>
      <entry value="3" name="MAV_ESTIMATOR_TYPE_VIO">
        <description>Visual-inertial estimate.</description>
      </entry>
      <entry value="4" name="MAV_ESTIMATOR_TYPE_GPS">
        <description>Plain GPS estimate.</description>
      </entry>
      <entry value="5" name="MAV_ESTIMATOR_TYPE_GPS_INS">
        <description>Estimator integrating GPS and inertial sensing.</description>
      </entry>
      <entry value="6" name="MAV_ESTIMATOR_TYPE_MOCAP">
        <description>Estimate from external motion capturing system.</description>
      </entry>
      <entry value="7" name="MAV_ESTIMATOR_TYPE_LIDAR">
        <description>Estimator based on lidar sensor input.</description>
      </entry>
      <entry value="8" name="MAV_ESTIMATOR_TYPE_AUTOPILOT">
        <description>Estimator on autopilot.</description>
      </entry>
    </enum>
    <enum name="ATTITUDE_TARGET_TYPEMASK" bitmask="true">
      <description>Bitmap to indicate which dimensions should be ignored by the vehicle: a value of 0b00000000 indicates that none of the setpoint dimensions should be ignored.</description>
      <entry value="1" name="ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE">
        <description>Ignore body roll rate</description>
      </entry>
      <entry value="2" name="ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE">
        <description>Ignore body pitch rate</description>
      </entry>
      <entry value="4" name="ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE">
        <description>Ignore body yaw rate</description>
      </entry>
      <entry value="32" name="ATTITUDE_TARGET_TYPEMASK_THRUST_BODY_SET">
        <description>Use 3D body thrust setpoint instead of throttle</description>
      </entry>
      <entry value="64" name="ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE">
        <description>Ignore throttle</description>
      </entry>
      <entry value="128" name="ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE">
        <description>Ignore attitude</description>
      </entry>
    </enum>
    <enum name="HIGHRES_IMU_UPDATED_FLAGS" bitmask="true">
      <description>Flags in the HIGHRES_IMU message indicate which fields have updated since the last message</description>
      <entry value="1" name="HIGHRES_IMU_UPDATED_XACC">
        <description>The value in the xacc field has been updated</description>
      </entry>
      <entry value="2" name="HIGHRES_IMU_UPDATED_YACC">
        <description>The value in the yacc field has been updated</description>
      </entry>
      <entry value="4" name="HIGHRES_IMU_UPDATED_ZACC">
        <description>The value in the zacc field has been updated since</description>
      </entry>
      <entry value="8" name="HIGHRES_IMU_UPDATED_XGYRO">
        <description>The value in the xgyro field has been updated</description>
      </entry>
      <entry value="16" name="HIGHRES_IMU_UPDATED_YGYRO">
        <description>The value in the ygyro field has been updated</description>
      </entry>
      <entry value="32" name="HIGHRES_IMU_UPDATED_ZGYRO">
        <description>The value in the zgyro field has been updated</description>
      </entry>
      <entry value="64" name="HIGHRES_IMU_UPDATED_XMAG">
        <description>The value in the xmag field has been updated</description>
      </entry>
      <entry value="128" name="HIGHRES_IMU_UPDATED_YMAG">
        <description>The value in the ymag field has been updated</description>
      </entry>
      <entry value="256" name="HIGHRES_IMU_UPDATED_ZMAG">
        <description>The value in the zmag field has been updated</description>
      </entry>
      <entry value="512" name="HIGHRES_IMU_UPDATED_ABS_PRESSURE">
        <description>The value in the abs_pressure field has been updated</description>
      </entry>
      <entry value="1024" name="HIGHRES_IMU_UPDATED_DIFF_PRESSURE">
        <description>The value in the diff_pressure field has been updated</description>
      </entry>
      <entry value="2048" name="HIGHRES_IMU_UPDATED_PRESSURE_ALT">
        <description>The value in the pressure_alt field has been updated</description>
      </entry>
      <entry value="4096" name="HIGHRES_IMU_UPDATED_TEMPERATURE">
        <description>The value in the temperature field has been updated</description>
      </entry>
    </enum>
    <enum name="MAV_CMD">
      <description>Commands to be executed by the MAV (only the entry the bridge sends; upstream's MAV_CMD has many more).</description>
      <entry value="511" name="MAV_CMD_SET_MESSAGE_INTERVAL" hasLocation="false" isDestination="false">
        <description>Set the interval between messages for a particular MAVLink message ID. This interface replaces REQUEST_DATA_STREAM.</description>
        <param index="1" label="Message ID" minValue="0" maxValue="16777215" increment="1">The MAVLink message ID</param>
        <param index="2" label="Interval" units="us" minValue="-1" increment="1">The interval between two messages. Set to -1 to disable and 0 to request default rate.</param>
        <param index="7" label="Response Target" minValue="0" maxValue="2" increment="1">Target address of message stream (if message has target address fields). 0: Flight-stack default (recommended), 1: address of requester, 2: broadcast.</param>
      </entry>
    </enum>
    <enum name="MAV_RESULT">
      <description>Result from a MAVLink command (MAV_CMD)</description>
      <entry value="0" name="MAV_RESULT_ACCEPTED">
        <description>Command is valid (is supported and has valid parameters), and was executed.</description>
      </entry>
      <entry value="1" name="MAV_RESULT_TEMPORARILY_REJECTED">
        <description>Command is valid, but cannot be executed at this time. This is used to indicate a problem that should be fixed just by waiting (e.g. a state machine is busy, can't arm because have not got GPS lock, etc.). Retrying later should work.</description>
      </entry>
      <entry value="2" name="MAV_RESULT_DENIED">
        <description>Command is invalid; it is supported but one or more parameter values are invalid (i.e. parameter reserved, value allowed by spec but not supported by flight stack, and so on). Retrying the same command and parameters will not work.</description>
      </entry>
      <entry value="3" name="MAV_RESULT_UNSUPPORTED">
        <description>Command is not supported (unknown).</description>
      </entry>
      <entry value="4" name="MAV_RESULT_FAILED">
        <description>Command is valid, but execution has failed. This is used to indicate any non-temporary or unexpected problem, i.e. any problem that must be fixed before the command can succeed/be retried. For example, attempting to write a file when out of memory, attempting to arm when sensors are not calibrated, etc.</description>
      </entry>
      <entry value="5" name="MAV_RESULT_IN_PROGRESS">
        <description>Command is valid and is being executed. This will be followed by further progress updates, i.e. the component may send further COMMAND_ACK messages with result MAV_RESULT_IN_PROGRESS (at a rate decided by the implementation), and must terminate by sending a COMMAND_ACK message with final result of the operation. The COMMAND_ACK.progress field can be used to indicate the progress of the operation. There is no need for the sender to retry the command, but if done during execution, the component will return MAV_RESULT_IN_PROGRESS with an updated progress.</description>
      </entry>
      <entry value="7" name="MAV_RESULT_COMMAND_LONG_ONLY">
        <description>Command is only accepted when sent as a COMMAND_LONG.</description>
      </entry>
      <entry value="8" name="MAV_RESULT_COMMAND_INT_ONLY">
        <description>Command is only accepted when sent as a COMMAND_INT.</description>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="31" name="ATTITUDE_QUATERNION">
      <description>The attitude in the aeronautical frame (right-handed, Z-down, X-front, Y-right), expressed as quaternion. Quaternion order is w, x, y, z and a zero rotation would be expressed as (1 0 0 0).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="float" name="q1">Quaternion component 1, w (1 in null-rotation)</field>
      <field type="float" name="q2">Quaternion component 2, x (0 in null-rotation)</field>
      <field type="float" name="q3">Quaternion component 3, y (0 in null-rotation)</field>
      <field type="float" name="q4">Quaternion component 4, z (0 in null-rotation)</field>
      <field type="float" name="rollspeed" units="rad/s">Roll angular speed</field>
      <field type="float" name="pitchspeed" units="rad/s">Pitch angular speed</field>
      <field type="float" name="yawspeed" units="rad/s">Yaw angular speed</field>
      <extensions/>
      <field type="float[4]" name="repr_offset_q" invalid="[0]">Rotation offset by which the attitude quaternion and angular speed vector should be rotated for user display (quaternion with [w, x, y, z] order, zero-rotation is [1, 0, 0, 0], send [0, 0, 0, 0] if field not supported). This field is intended for systems in which the reference attitude may change during flight. For example, tailsitters VTOLs rotate their reference attitude by 90 degrees between hover mode and fixed wing mode, thus repr_offset_q is equal to [1, 0, 0, 0] in hover mode and equal to [0.7071, 0, 0.7071, 0] in fixed wing mode.</field>
    </message>
    <message id="32" name="LOCAL_POSITION_NED">
      <description>The filtered local position (e.g. fused computer vision and accelerometers). Coordinate frame is right-handed, Z-axis down (aeronautical frame, NED / north-east-down convention)</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="float" name="x" units="m">X Position</field>
      <field type="float" name="y" units="m">Y Position</field>
      <field type="float" name="z" units="m">Z Position</field>
      <field type="float" name="vx" units="m/s">X Speed</field>
      <field type="float" name="vy" units="m/s">Y Speed</field>
      <field type="float" name="vz" units="m/s">Z Speed</field>
    </message>
    <message id="76" name="COMMAND_LONG">
      <description>Send a command with up to seven parameters to the MAV. COMMAND_INT is generally preferred when sending MAV_CMD commands that include positional information; it offers higher precision and allows the MAV_FRAME to be specified (which may otherwise be ambiguous, particularly for altitude). The command microservice is documented at https://mavlink.io/en/services/command.html</description>
      <field type="uint8_t" name="target_system">System which should execute the command</field>
      <field type="uint8_t" name="target_component">Component which should execute the command, 0 for all components</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command ID (of command to send).</field>
      <field type="uint8_t" name="confirmation">0: First transmission of this command. 1-255: Confirmation transmissions (e.g. for kill command)</field>
      <field type="float" name="param1">Parameter 1 (for the specific command).</field>
      <field type="float" name="param2">Parameter 2 (for the specific command).</field>
      <field type="float" name="param3">Parameter 3 (for the specific command).</field>
      <field type="float" name="param4">Parameter 4 (for the specific command).</field>
      <field type="float" name="param5">Parameter 5 (for the specific command).</field>
      <field type="float" name="param6">Parameter 6 (for the specific command).</field>
      <field type="float" name="param7">Parameter 7 (for the specific command).</field>
    </message>
    <message id="77" name="COMMAND_ACK">
      <description>Report status of a command. Includes feedback whether the command was executed. The command microservice is documented at https://mavlink.io/en/services/command.html</description>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command ID (of acknowledged command).</field>
      <field type="uint8_t" name="result" enum="MAV_RESULT">Result of command.</field>
      <extensions/>
      <field type="uint8_t" name="progress">Also used as result_param1, it can be set with a enum containing the errors reasons of why the command was denied or the progress percentage or 255 if unknown the progress when result is MAV_RESULT_IN_PROGRESS.</field>
      <field type="int32_t" name="result_param2">Additional parameter of the result, example: which parameter of MAV_CMD_NAV_WAYPOINT caused it to be denied.</field>
      <field type="uint8_t" name="target_system">System which requested the command to be executed</field>
      <field type="uint8_t" name="target_component">Component which requested the command to be executed</field>
    </message>
    <message id="82" name="SET_ATTITUDE_TARGET">
      <description>Sets a desired vehicle attitude. Used by an external controller to command the vehicle (manual controller or other system).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint8_t" name="type_mask" enum="ATTITUDE_TARGET_TYPEMASK">Bitmap to indicate which dimensions should be ignored by the vehicle.</field>
      <field type="float[4]" name="q">Attitude quaternion (w, x, y, z order, zero-rotation is 1, 0, 0, 0) from MAV_FRAME_LOCAL_NED to MAV_FRAME_BODY_FRD</field>
      <field type="float" name="body_roll_rate" units="rad/s">Body roll rate</field>
      <field type="float" name="body_pitch_rate" units="rad/s">Body pitch rate</field>
      <field type="float" name="body_yaw_rate" units="rad/s">Body yaw rate</field>
      <field type="float" name="thrust">Collective thrust, normalized to 0 .. 1 (-1 .. 1 for vehicles capable of reverse thrust)</field>
      <extensions/>
      <field type="float[3]" name="thrust_body">3D thrust setpoint in the body NED frame, normalized to -1 .. 1</field>
    </message>
    <message id="105" name="HIGHRES_IMU">
      <description>The IMU readings in SI units in NED body frame</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (UNIX Epoch time or time since system boot). The receiving end can infer timestamp format (since 1.1.1970 or since system boot) by checking for the magnitude of the number.</field>
      <field type="float" name="xacc" units="m/s/s">X acceleration</field>
      <field type="float" name="yacc" units="m/s/s">Y acceleration</field>
      <field type="float" name="zacc" units="m/s/s">Z acceleration</field>
      <field type="float" name="xgyro" units="rad/s">Angular speed around X axis</field>
      <field type="float" name="ygyro" units="rad/s">Angular speed around Y axis</field>
      <field type="float" name="zgyro" units="rad/s">Angular speed around Z axis</field>
      <field type="float" name="xmag" units="gauss">X Magnetic field</field>
      <field type="float" name="ymag" units="gauss">Y Magnetic field</field>
      <field type="float" name="zmag" units="gauss">Z Magnetic field</field>
      <field type="float" name="abs_pressure" units="hPa">Absolute pressure</field>
      <field type="float" name="diff_pressure" units="hPa">Differential pressure</field>
      <field type="float" name="pressure_alt">Altitude calculated from pressure</field>
      <field type="float" name="temperature" units="degC">Temperature</field>
      <field type="uint16_t" name="fields_updated" enum="HIGHRES_IMU_UPDATED_FLAGS">Bitmap for fields that have updated since last message</field>
      <extensions/>
      <field type="uint8_t" name="id" instance="true">Id. Ids are numbered from 0 and map to IMUs numbered from 1 (e.g. IMU1 will have a message with id=0)</field>
    </message>
    <message id="139" name="SET_ACTUATOR_CONTROL_TARGET">
      <description>Set the vehicle attitude and body angular rates.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (UNIX Epoch time or time since system boot). The receiving end can infer timestamp format (since 1.1.1970 or since system boot) by checking for the magnitude of the number.</field>
      <field type="uint8_t" name="group_mlx">Actuator group. The "_mlx" indicates this is a multi-instance message and a MAVLink parser should use this field to difference between instances.</field>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="float[8]" name="controls">Actuator controls. Normed to -1..+1 where 0 is neutral position. Throttle for single rotation direction motors is 0..1, negative range for reverse direction. Standard mapping for attitude controls (group 0): (index 0-7): roll, pitch, yaw, throttle, flaps, spoilers, airbrakes, landing gear. Load a pass-through mixer to repurpose them as generic outputs.</field>
    </message>
    <message id="291" name="ESC_STATUS">
      <wip/>
      <!-- This message is work-in-progress and it can therefore change. It should NOT be used in stable production environments. -->
      <description>ESC information for higher rate streaming. Recommended streaming rate is ~10 Hz. Information that changes more slowly is sent in ESC_INFO. It should typically only be streamed on high-bandwidth links (i.e. to a companion computer).</description>
      <field type="uint8_t" name="index" instance="true">Index of the first ESC in this message (ESC are indexed in motor order). minValue = 0, maxValue = 60, increment = 4.</field>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (UNIX Epoch time or time since system boot). The receiving end can infer timestamp format (since 1.1.1970 or since system boot) by checking for the magnitude the number.</field>
      <field type="int32_t[4]" name="rpm" units="rpm">Reported motor RPM from each ESC (negative for reverse rotation).</field>
      <field type="float[4]" name="voltage" units="V">Voltage measured from each ESC.</field>
      <field type="float[4]" name="current" units="A">Current measured from each ESC.</field>
    </message>
    <message id="331" name="ODOMETRY">
      <description>Odometry message to communicate odometry information with an external interface. Fits ROS REP 147 standard for aerial vehicles (http://www.ros.org/reps/rep-0147.html).</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (UNIX Epoch time or time since system boot). The receiving end can infer timestamp format (since 1.1.1970 or since system boot) by checking for the magnitude of the number.</field>
      <field type="uint8_t" name="frame_id" enum="MAV_FRAME">Coordinate frame of reference for the pose data.</field>
      <field type="uint8_t" name="child_frame_id" enum="MAV_FRAME">Coordinate frame of reference for the velocity in free space (twist) data.</field>
      <field type="float" name="x" units="m">X Position</field>
      <field type="float" name="y" units="m">Y Position</field>
      <field type="float" name="z" units="m">Z Position</field>
      <field type="float[4]" name="q">Quaternion components, w, x, y, z (1 0 0 0 is the null-rotation)</field>
      <field type="float" name="vx" units="m/s">X linear speed</field>
      <field type="float" name="vy" units="m/s">Y linear speed</field>
      <field type="float" name="vz" units="m/s">Z linear speed</field>
      <field type="float" name="rollspeed" units="rad/s">Roll angular speed</field>
      <field type="float" name="pitchspeed" units="rad/s">Pitch angular speed</field>
      <field type="float" name="yawspeed" units="rad/s">Yaw angular speed</field>
      <field type="float[21]" name="pose_covariance" invalid="[NaN:]">Row-major representation of a 6x6 pose cross-covariance matrix upper right triangle (states: x, y, z, roll, pitch, yaw; first six entries are the first ROW, next five entries are the second ROW, etc.). If unknown, assign NaN value to first element in the array.</field>
      <field type="float[21]" name="velocity_covariance" invalid="[NaN:]">Row-major representation of a 6x6 velocity cross-covariance matrix upper right triangle (states: vx, vy, vz, rollspeed, pitchspeed, yawspeed; first six entries are the first ROW, next five entries are the second ROW, etc.). If unknown, assign NaN value to first element in the array.</field>
      <extensions/>
      <field type="uint8_t" name="reset_counter">Estimate reset counter. This should be incremented when the estimate resets in any of the dimensions (position, velocity, attitude, angular speed). This is designed to be used when e.g an external SLAM system detects a loop-closure and the estimate jumps.</field>
      <field type="uint8_t" name="estimator_type" enum="MAV_ESTIMATOR_TYPE">Type of estimator that is providing the odometry.</field>
      <field type="int8_t" name="quality" units="%" invalid="0">Optional odometry quality metric as a percentage. -1 = odometry has failed, 0 = unknown/unset quality, 1 = worst quality, 100 = best quality</field>
    </message>
  </messages>
</mavlink>
