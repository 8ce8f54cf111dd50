#pragma once
/**
 * @file mavlink_bridge.h
 * @brief The mavlink_bridge node/nodelet: the vehicle side of the topic contract (docs/conventions.md),
 *        spoken to a flight board (PX4, ArduPilot, custom firmware) over MAVLink 2 on UDP or
 *        serial. A controller cannot tell it from multirotor_sim. It converts (core:
 *        aerial_phri/bridge/), packs/unpacks (mavgen C headers of mavlink/aerial_phri.xml),
 *        publishes. docs/mavlink_bridge.md: setup, firmware versions, limits.
 *
 * In (from the board): HEARTBEAT (link, arming), ODOMETRY or ATTITUDE_QUATERNION +
 * LOCAL_POSITION_NED (paired by board time), HIGHRES_IMU, ESC_STATUS, COMMAND_ACK. Out (topics,
 * vehicle namespace): odometry (pose in `world` ENU, twist in `<ns>/base_link` FLU), imu (with orientation), motor_speed/measured
 * (rad/s by rotor index), tf world -> <ns>/base_link, mavlink_bridge/status (std_msgs/String,
 * latched, "key=value ..." with link state and counters).
 * In (topics): motor_speed/command (~command_level: motor -> SET_ACTUATOR_CONTROL_TARGET) or
 * command/attitude_thrust (attitude -> SET_ATTITUDE_TARGET). Out (to the board): those, a
 * HEARTBEAT at 1 Hz (MAV_TYPE_ONBOARD_CONTROLLER) and COMMAND_LONG SET_MESSAGE_INTERVAL.
 *
 * Safety: a command goes to the board only if the link is healthy (a valid board message within
 * ~link_timeout and a heartbeat within ~heartbeat_timeout, wall clock), the board's last heartbeat
 * reports armed, the command answers a state this bridge published within ~command_max_age and
 * every value is finite and in range. On link loss the bridge stops forwarding, publishes
 * status link=lost and, having nothing from the board, publishes no odometry or imu: the
 * controller's stale-odometry failsafe engages (and the board's own offboard-loss failsafe).
 * Bad frames (CRC, truncation, unknown ids), foreign system/component ids and out-of-range
 * fields are counted and dropped. On UDP the parser restarts at each datagram (a datagram is a
 * unit: junk in one cannot swallow the next frame); serial keeps one stream parser.
 * MAVLink 2 signing (~signing/key_file, off by default): every frame sent is signed; with
 * ~signing/require_incoming, unsigned, forged and replayed board frames are counted and dropped.
 * Streams: SET_MESSAGE_INTERVAL for ~streams/rates once the link is up (again after each loss),
 * answered by COMMAND_ACK (a refusal is a named warning; ~streams/request false skips it).
 */
#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <aerial_phri/AttitudeThrust.h>
#include <aerial_phri/RotorSpeeds.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "aerial_phri/bridge/attitude_position_pairer.h"
#include "aerial_phri/bridge/board_clock.h"
#include "aerial_phri/bridge/board_codec.h"
#include "aerial_phri/bridge/link_monitor.h"
#include "aerial_phri/bridge/thrust_curve.h"
#include "mavlink_transport.h"

namespace aerial_phri {

struct MavlinkBridgeImpl;  // holds the MAVLink C parser state (kept out of this header)

class MavlinkBridge {
 public:
  /// nh: vehicle namespace (topics), pnh: private parameters. Throws std::runtime_error naming the
  /// parameter (full name) for an invalid setting or a transport that cannot be opened.
  MavlinkBridge(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~MavlinkBridge();

 private:
  enum class Level { kMotor, kAttitude };
  struct Sent {  // a state this bridge published: answers must carry its stamp
    ros::Time stamp;
    uint64_t board_time_usec;
    double wall_received;
    bool state;     // odometry (a state a controller answers), not imu
    bool answered;  // a command answered it, or a later one (then counted as unanswered)
  };
  struct StreamRequest {  // SET_MESSAGE_INTERVAL for one message the bridge reads
    std::string name;
    uint32_t msgid = 0;
    double rate_hz = 0.0;  // 0: stop the stream (interval -1)
    int tries = 0;
    double sent_wall = -1.0;
    bool done = false;
  };

  void readParams();
  void receiveLoop();
  void handleFrame(double wall, const void* msg);
  void publishState(const bridge::VehicleStateEnu& s, uint64_t board_time_usec, double wall);
  void publishPair(const bridge::AttitudePositionPairer::Pair& pair, double wall);
  void handleBadSignature(const void* msg);
  void requestStreams(double wall);
  void onCommandAck(uint16_t command, uint8_t result);
  /// Counts commands lost before the callback (roscpp's subscriber queue drops the oldest
  /// silently): header.seq is set per publication by roscpp and rospy on a serialised link.
  void noteCommandSeq(const std::string& publisher, uint32_t seq);
  void onMotorCommand(const ros::MessageEvent<const aerial_phri::RotorSpeeds>& event);
  void onAttitudeCommand(const ros::MessageEvent<const aerial_phri::AttitudeThrust>& event);
  /// Common gate for both levels: source, link, arming, stamp; fills the board time it answers.
  bool admitCommand(const std::string& publisher, const ros::Time& stamp, uint64_t* board_time_usec,
                    double* wall_received);
  void sendHeartbeat();
  bool sendMessage(const void* msg);
  void updateLink(double wall);
  void publishStatus();
  std::string statusText();
  std::string pfx(const std::string& key) const { return pnh_.resolveName(key); }
  /// ROS stamp for a board time (us), through the board clock (one stamp per board sample). False
  /// for a board time outside the accepted range (BoardClock::kMaxBoardUsec, or beyond ros::Time
  /// for ~stamps board): the message is rejected, counted, warned about with `field`.
  bool boardStamp(uint64_t board_usec, const char* field, ros::Time* stamp);
  bool boardStampLocked(uint64_t board_usec, const char* field, ros::Time* stamp);  // mutex_ held
  /// The range check of boardStamp alone (counted in rx_rejected, warned about naming `field`).
  bool boardTimeAccepted(uint64_t board_usec, const char* field);

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<MavlinkBridgeImpl> impl_;
  std::unique_ptr<MavlinkTransport> transport_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  ros::Publisher odom_pub_, imu_pub_, measured_pub_, status_pub_;
  ros::Subscriber command_sub_;

  // Parameters.
  std::string transport_name_ = "udp";
  UdpEndpoints udp_;
  std::string serial_device_;
  int serial_baud_ = 921600;
  int system_id_ = 245, component_id_ = 191;  // ours (MAV_COMP_ID_ONBOARD_COMPUTER)
  int board_system_id_ = 1, board_component_id_ = 1;
  Level level_ = Level::kMotor;
  int rotor_count_ = 0;
  bridge::MotorMap motor_map_;
  int actuator_group_ = 0;
  bridge::ThrustCurveParams curve_params_;
  std::unique_ptr<bridge::ThrustCurve> curve_;
  bool use_thrust_body_ = false;
  bridge::AttitudeLimits attitude_limits_;
  bridge::BoardLimits board_limits_;
  bridge::LinkMonitorParams link_params_;
  double command_max_age_ = 0.1;
  std::string command_source_;
  std::string world_frame_ = "world", body_frame_;
  bool publish_tf_ = true;
  int command_queue_size_ = 100;
  bridge::AttitudePositionPairerParams pairing_params_;
  std::string signing_key_file_;  // "" = signing off
  bool signing_require_ = true, signing_sign_outgoing_ = true;
  int signing_link_id_ = 0;
  bool streams_request_ = true;
  double streams_ack_timeout_ = 1.0;
  int streams_retries_ = 3;

  // State (the receive thread and the command callbacks share it under mutex_).
  std::mutex mutex_;
  std::unique_ptr<bridge::LinkMonitor> link_;
  bridge::BoardClockParams clock_params_;
  enum class Stamps { kSynced, kBoard, kArrival } stamps_ = Stamps::kSynced;
  std::unique_ptr<bridge::BoardClock> clock_;
  std::unique_ptr<bridge::AttitudePositionPairer> pairer_;
  std::vector<StreamRequest> streams_;  // receive thread only
  std::map<std::string, uint32_t> command_seq_;  // last header.seq per publisher
  std::deque<Sent> sent_;  // newest last
  ros::Time last_answered_;
  bool have_attitude_ = false;
  Eigen::Quaterniond q_W_B_ = Eigen::Quaterniond::Identity();
  double attitude_wall_ = -1.0;
  double odometry_msg_wall_ = -1.0;  // last ODOMETRY (then ATTITUDE_QUATERNION is not used)
  bool have_local_position_ = false;
  bridge::LocalPositionNed local_position_;
  double local_position_wall_ = -1.0;
  Eigen::VectorXd measured_;
  std::vector<bool> measured_seen_;
  std::vector<double> latency_s_;  // received ODOMETRY -> sent command, wall

  // Counters.
  std::atomic<uint64_t> rx_ok_{0}, rx_bad_crc_{0}, rx_parse_errors_{0}, rx_wrong_source_{0},
      rx_rejected_{0}, rx_unused_{0}, tx_commands_{0}, tx_blocked_{0}, tx_rejected_{0},
      tx_stale_{0}, tx_foreign_{0}, tx_heartbeats_{0}, tx_errors_{0}, rx_unsigned_{0}, rx_forged_{0},
      rx_replayed_{0}, rx_truncated_{0}, rx_pair_dropped_{0}, cmd_received_{0}, cmd_lost_{0},
      states_unanswered_{0}, streams_accepted_{0}, streams_refused_{0}, streams_unanswered_{0};

  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace aerial_phri
