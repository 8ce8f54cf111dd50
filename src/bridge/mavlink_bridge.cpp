// mavlink_bridge: topic contract <-> MAVLink 2 flight board (see mavlink_bridge.h).
#include "mavlink_bridge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>
#include <geometry_msgs/TransformStamped.h>

// mavgen output of mavlink/aerial_phri.xml (MAVLink 2), generated at configure time.
#include <aerial_phri/mavlink.h>

#include "common/log_throttle.h"
#include "common/multirotor_controller_topics.h"
#include "mavlink_signing.h"

namespace aerial_phri {

struct MavlinkBridgeImpl {
  // Per-instance parser and sender state (not the library's global channel tables, so two bridges
  // in one nodelet manager do not share a parser).
  mavlink_message_t rx_buffer{};
  mavlink_status_t rx_status{};
  mavlink_status_t tx_status{};
  std::mutex tx_mutex;
  // Signing (mavlink_helpers.h): separate state for each direction, as the two run on different
  // threads; the receive side's timestamp is kept at least at the clock, so a new stream more than
  // one minute old is refused (the specification's start-up rule).
  mavlink_signing_t tx_signing{};
  mavlink_signing_t rx_signing{};
  mavlink_signing_streams_t rx_streams{};

  void refreshTxTimestamp() {  // tx_mutex held
    const uint64_t now = signingTimestampNow();
    if (now > tx_signing.timestamp) tx_signing.timestamp = now;  // monotonic: +1 per frame otherwise
  }
  void resetParser() {
    rx_status.parse_state = MAVLINK_PARSE_STATE_IDLE;
    rx_status.msg_received = MAVLINK_FRAMING_INCOMPLETE;
    rx_buffer.len = 0;
  }
};

namespace {

double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& key, const T& fallback) {
  T v;
  return pnh.getParam(key, v) ? v : fallback;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

constexpr size_t kSentDepth = 256;      // published stamps remembered for answers
constexpr size_t kLatencySamples = 200000;

struct StreamId {
  const char* name;
  uint32_t msgid;
};
// The messages the bridge reads (and may ask the board for).
constexpr StreamId kStreams[] = {{"ODOMETRY", MAVLINK_MSG_ID_ODOMETRY},
                                 {"ATTITUDE_QUATERNION", MAVLINK_MSG_ID_ATTITUDE_QUATERNION},
                                 {"LOCAL_POSITION_NED", MAVLINK_MSG_ID_LOCAL_POSITION_NED},
                                 {"HIGHRES_IMU", MAVLINK_MSG_ID_HIGHRES_IMU},
                                 {"ESC_STATUS", MAVLINK_MSG_ID_ESC_STATUS}};

const char* mavResultName(uint8_t r) {
  switch (r) {
    case MAV_RESULT_ACCEPTED: return "MAV_RESULT_ACCEPTED";
    case MAV_RESULT_TEMPORARILY_REJECTED: return "MAV_RESULT_TEMPORARILY_REJECTED";
    case MAV_RESULT_DENIED: return "MAV_RESULT_DENIED";
    case MAV_RESULT_UNSUPPORTED: return "MAV_RESULT_UNSUPPORTED";
    case MAV_RESULT_FAILED: return "MAV_RESULT_FAILED";
    case MAV_RESULT_IN_PROGRESS: return "MAV_RESULT_IN_PROGRESS";
    default: return "MAV_RESULT_?";
  }
}

}  // namespace

MavlinkBridge::MavlinkBridge(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), impl_(new MavlinkBridgeImpl) {
  readParams();
  link_.reset(new bridge::LinkMonitor(link_params_));
  clock_.reset(new bridge::BoardClock(clock_params_));
  curve_.reset(new bridge::ThrustCurve(curve_params_));
  pairer_.reset(new bridge::AttitudePositionPairer(pairing_params_));
  if (!signing_key_file_.empty()) {
    const std::array<uint8_t, 32> key = loadSigningKey(signing_key_file_, pfx("signing/key_file"));
    for (mavlink_signing_t* sg : {&impl_->tx_signing, &impl_->rx_signing}) {
      std::copy(key.begin(), key.end(), sg->secret_key);
      sg->link_id = static_cast<uint8_t>(signing_link_id_);
      sg->timestamp = signingTimestampNow();
      sg->accept_unsigned_callback = nullptr;  // no message is accepted unsigned
    }
    if (signing_sign_outgoing_) {
      impl_->tx_signing.flags = MAVLINK_SIGNING_FLAG_SIGN_OUTGOING;
      impl_->tx_status.signing = &impl_->tx_signing;
    }
    if (signing_require_) {
      impl_->rx_status.signing = &impl_->rx_signing;
      impl_->rx_status.signing_streams = &impl_->rx_streams;
    }
  }
  measured_ = Eigen::VectorXd::Zero(rotor_count_);
  measured_seen_.assign(rotor_count_, false);

  try {
    if (transport_name_ == "udp") {
      transport_ = openUdpTransport(udp_);
    } else {
      transport_ = openSerialTransport(serial_device_, serial_baud_);
    }
  } catch (const std::exception& e) {  // the transport names the key; give its full name
    throw std::runtime_error(pnh_.getNamespace() + "/" + e.what());
  }

  odom_pub_ = nh_.advertise<nav_msgs::Odometry>(topics::kOdometry, 10);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>(topics::kImu, 10);
  measured_pub_ = nh_.advertise<aerial_phri::RotorSpeeds>(topics::kMotorMeasured, 10);
  status_pub_ = nh_.advertise<std_msgs::String>("mavlink_bridge/status", 1, true);
  if (publish_tf_) tf_.reset(new tf2_ros::TransformBroadcaster());
  if (level_ == Level::kMotor) {
    command_sub_ = nh_.subscribe(topics::kMotorCommand, command_queue_size_, &MavlinkBridge::onMotorCommand, this,
                                 ros::TransportHints().tcpNoDelay());
  } else {
    command_sub_ = nh_.subscribe(topics::kAttitudeThrust, command_queue_size_, &MavlinkBridge::onAttitudeCommand, this,
                                 ros::TransportHints().tcpNoDelay());
  }
  ROS_INFO("mavlink_bridge: %s, board %d/%d, %s level, %d rotors, link_timeout %.3f s",
           transport_->describe().c_str(), board_system_id_, board_component_id_,
           level_ == Level::kMotor ? "motor (SET_ACTUATOR_CONTROL_TARGET)" : "attitude (SET_ATTITUDE_TARGET)",
           rotor_count_, link_params_.link_timeout);
  if (!signing_key_file_.empty())
    ROS_INFO("mavlink_bridge: MAVLink 2 signing on (key %s, link_id %d): outgoing %s, incoming %s",
             signing_key_file_.c_str(), signing_link_id_, signing_sign_outgoing_ ? "signed" : "unsigned",
             signing_require_ ? "must carry a valid signature" : "not checked");
  publishStatus();
  thread_ = std::thread(&MavlinkBridge::receiveLoop, this);
}

MavlinkBridge::~MavlinkBridge() {
  command_sub_.shutdown();  // no command callback may touch the state destroyed below
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!latency_s_.empty())
    ROS_INFO("mavlink_bridge: ODOMETRY received -> command sent, %zu samples: p50 %.1f us, p99 %.1f us",
             latency_s_.size(), 1e6 * percentile(latency_s_, 0.5), 1e6 * percentile(latency_s_, 0.99));
}

void MavlinkBridge::readParams() {
  auto fail = [this](const std::string& key, const std::string& what) {
    throw std::runtime_error(pfx(key) + " " + what);
  };
  transport_name_ = param<std::string>(pnh_, "transport", "udp");
  if (transport_name_ != "udp" && transport_name_ != "serial")
    fail("transport", "= '" + transport_name_ + "' must be 'udp' or 'serial'");
  udp_.bind_address = param<std::string>(pnh_, "udp/bind_address", udp_.bind_address);
  udp_.bind_port = param<int>(pnh_, "udp/bind_port", udp_.bind_port);
  udp_.remote_address = param<std::string>(pnh_, "udp/remote_address", udp_.remote_address);
  udp_.remote_port = param<int>(pnh_, "udp/remote_port", udp_.remote_port);
  if (udp_.bind_port < 1 || udp_.bind_port > 65535) fail("udp/bind_port", "must be in [1, 65535]");
  if (udp_.remote_port < 0 || udp_.remote_port > 65535) fail("udp/remote_port", "must be in [0, 65535] (0: learn from the board)");
  serial_device_ = param<std::string>(pnh_, "serial/device", "/dev/ttyACM0");
  serial_baud_ = param<int>(pnh_, "serial/baud", serial_baud_);

  system_id_ = param<int>(pnh_, "system_id", system_id_);
  component_id_ = param<int>(pnh_, "component_id", component_id_);
  board_system_id_ = param<int>(pnh_, "board/system_id", board_system_id_);
  board_component_id_ = param<int>(pnh_, "board/component_id", board_component_id_);
  if (system_id_ < 1 || system_id_ > 255) fail("system_id", "must be in [1, 255]");
  if (component_id_ < 1 || component_id_ > 255) fail("component_id", "must be in [1, 255]");
  if (board_system_id_ < 1 || board_system_id_ > 255) fail("board/system_id", "must be in [1, 255]");
  if (board_component_id_ < 0 || board_component_id_ > 255) fail("board/component_id", "must be in [0, 255] (0: any)");
  if (system_id_ == board_system_id_ && component_id_ == board_component_id_)
    fail("component_id", "must differ from board/component_id when system_id == board/system_id");

  const std::string level = param<std::string>(pnh_, "command_level", "motor");
  if (level == "motor") level_ = Level::kMotor;
  else if (level == "attitude") level_ = Level::kAttitude;
  else fail("command_level", "= '" + level + "' must be 'motor' or 'attitude'");

  rotor_count_ = param<int>(pnh_, "rotor_count", 0);
  if (rotor_count_ < 1 || rotor_count_ > 8) fail("rotor_count", "must be in [1, 8] (SET_ACTUATOR_CONTROL_TARGET has 8 outputs)");
  std::vector<int> map;
  if (!pnh_.getParam("motor_map", map)) {
    for (int i = 0; i < rotor_count_; ++i) map.push_back(i);
  }
  if (static_cast<int>(map.size()) != rotor_count_)
    fail("motor_map", "has " + std::to_string(map.size()) + " entries, rotor_count is " + std::to_string(rotor_count_));
  motor_map_.motor_of_rotor = map;
  const std::string map_error = motor_map_.validate(pfx("motor_map"), 8);
  if (!map_error.empty()) throw std::runtime_error(map_error);
  actuator_group_ = param<int>(pnh_, "actuator_group", 0);
  if (actuator_group_ < 0 || actuator_group_ > 3) fail("actuator_group", "must be in [0, 3]");

  curve_params_.omega_max = param<double>(pnh_, "thrust_curve/omega_max", 0.0);
  curve_params_.model_factor = param<double>(pnh_, "thrust_curve/model_factor", 0.0);
  curve_params_.max_thrust = param<double>(pnh_, "thrust_curve/max_thrust", 0.0);
  std::string err = curve_params_.validate(pfx("thrust_curve"), level_ == Level::kAttitude);
  if (!err.empty()) throw std::runtime_error(err);
  use_thrust_body_ = param<bool>(pnh_, "attitude/use_thrust_body", false);
  attitude_limits_.max_body_rate = param<double>(pnh_, "attitude/max_body_rate", attitude_limits_.max_body_rate);
  err = attitude_limits_.validate(pfx("attitude"));
  if (!err.empty()) throw std::runtime_error(err);

  board_limits_.max_position = param<double>(pnh_, "limits/max_position", board_limits_.max_position);
  board_limits_.max_velocity = param<double>(pnh_, "limits/max_velocity", board_limits_.max_velocity);
  board_limits_.max_body_rate = param<double>(pnh_, "limits/max_body_rate", board_limits_.max_body_rate);
  board_limits_.max_acceleration = param<double>(pnh_, "limits/max_acceleration", board_limits_.max_acceleration);
  err = board_limits_.validate(pfx("limits"));
  if (!err.empty()) throw std::runtime_error(err);

  link_params_.link_timeout = param<double>(pnh_, "link_timeout", link_params_.link_timeout);
  link_params_.heartbeat_timeout = param<double>(pnh_, "heartbeat_timeout", link_params_.heartbeat_timeout);
  err = link_params_.validate();
  if (!err.empty()) throw std::runtime_error(pnh_.resolveName("") + "/" + err);
  command_max_age_ = param<double>(pnh_, "command_max_age", command_max_age_);
  if (!std::isfinite(command_max_age_) || command_max_age_ <= 0.0 || command_max_age_ > 5.0)
    fail("command_max_age", "must be in (0, 5] s");
  command_source_ = param<std::string>(pnh_, "command_source", "");
  clock_params_.resync_threshold = param<double>(pnh_, "clock/resync_threshold", clock_params_.resync_threshold);
  err = clock_params_.validate(pfx("clock"));
  if (!err.empty()) throw std::runtime_error(err);
  // Stamps of the published state: synced = board time through the board clock (board_clock.h), board =
  // the board's time as is (a board on the ROS clock: a simulator behind MAVLink, TIMESYNC'd
  // firmware), arrival = ros::Time::now() at reception.
  const std::string stamps = param<std::string>(pnh_, "stamps", "synced");
  if (stamps == "synced") stamps_ = Stamps::kSynced;
  else if (stamps == "board") stamps_ = Stamps::kBoard;
  else if (stamps == "arrival") stamps_ = Stamps::kArrival;
  else fail("stamps", "= '" + stamps + "' must be 'synced', 'board' or 'arrival'");

  world_frame_ = param<std::string>(pnh_, "world_frame", "world");
  std::string ns = nh_.getNamespace();
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  body_frame_ = param<std::string>(pnh_, "body_frame", ns.empty() ? "base_link" : ns + "/base_link");
  if (world_frame_.empty() || world_frame_.front() == '/') fail("world_frame", "must be non-empty and not start with '/'");
  if (body_frame_.empty() || body_frame_.front() == '/') fail("body_frame", "must be non-empty and not start with '/'");
  publish_tf_ = param<bool>(pnh_, "publish_tf", true);

  command_queue_size_ = param<int>(pnh_, "command_queue_size", command_queue_size_);
  if (command_queue_size_ < 0 || command_queue_size_ > 100000)
    fail("command_queue_size", "must be in [0, 100000] (0: unbounded)");
  const double max_skew = param<double>(pnh_, "pairing/max_skew", 1e-3 * pairing_params_.max_skew_ms);
  if (!std::isfinite(max_skew) || max_skew < 0.001 || max_skew > 1.0) fail("pairing/max_skew", "must be in [0.001, 1] s");
  pairing_params_.max_skew_ms = static_cast<uint32_t>(std::lround(max_skew * 1e3));

  signing_key_file_ = param<std::string>(pnh_, "signing/key_file", "");
  signing_require_ = param<bool>(pnh_, "signing/require_incoming", true);
  signing_sign_outgoing_ = param<bool>(pnh_, "signing/sign_outgoing", true);
  signing_link_id_ = param<int>(pnh_, "signing/link_id", 0);
  if (signing_link_id_ < 0 || signing_link_id_ > 255) fail("signing/link_id", "must be in [0, 255]");

  streams_request_ = param<bool>(pnh_, "streams/request", true);
  streams_ack_timeout_ = param<double>(pnh_, "streams/ack_timeout", streams_ack_timeout_);
  if (!std::isfinite(streams_ack_timeout_) || streams_ack_timeout_ <= 0.0 || streams_ack_timeout_ > 10.0)
    fail("streams/ack_timeout", "must be in (0, 10] s");
  streams_retries_ = param<int>(pnh_, "streams/retries", streams_retries_);
  if (streams_retries_ < 1 || streams_retries_ > 10) fail("streams/retries", "must be in [1, 10]");
  std::map<std::string, double> rates;
  if (!pnh_.getParam("streams/rates", rates)) {
    if (pnh_.hasParam("streams/rates")) fail("streams/rates", "must be a map of message name to rate (Hz)");
    rates = {{"ODOMETRY", 250.0}, {"HIGHRES_IMU", 250.0}, {"ESC_STATUS", 50.0}};
  }
  streams_.clear();
  for (const auto& kv : rates) {
    const StreamId* id = nullptr;
    for (const StreamId& k : kStreams)
      if (kv.first == k.name) id = &k;
    if (!id) fail("streams/rates/" + kv.first, "is not a message the bridge reads (ODOMETRY, ATTITUDE_QUATERNION, "
                                               "LOCAL_POSITION_NED, HIGHRES_IMU, ESC_STATUS)");
    if (!std::isfinite(kv.second) || kv.second < 0.0 || kv.second > 10000.0)
      fail("streams/rates/" + kv.first, "= " + std::to_string(kv.second) + " must be in [0, 10000] Hz (0: stop it)");
    StreamRequest r;
    r.name = kv.first;
    r.msgid = id->msgid;
    r.rate_hz = kv.second;
    streams_.push_back(r);
  }
}

// --- receive side ---------------------------------------------------------------------------

void MavlinkBridge::receiveLoop() {
  std::array<uint8_t, 2048> buf;
  double next_heartbeat = 0.0, next_status = 0.0;
  while (running_ && ros::ok()) {
    const long n = transport_->read(buf.data(), buf.size(), 5);
    const double wall = wallNow();
    if (n < 0) {
      AERIAL_PHRI_ERROR_THROTTLE(1.0, "mavlink_bridge: %s read error", transport_->describe().c_str());
    }
    if (n > 0 && impl_->rx_status.signing) {
      const uint64_t now = signingTimestampNow();
      if (now > impl_->rx_signing.timestamp) impl_->rx_signing.timestamp = now;
    }
    for (long i = 0; i < n; ++i) {
      mavlink_message_t msg;
      mavlink_status_t st;
      MavlinkBridgeImpl& p = *impl_;
      const uint8_t c = buf[i];
      const uint16_t errors_before = p.rx_status.parse_error;
      const uint8_t r = mavlink_frame_char_buffer(&p.rx_buffer, &p.rx_status, c, &msg, &st);
      if (r == MAVLINK_FRAMING_OK) {
        handleFrame(wall, &msg);
      } else if (r == MAVLINK_FRAMING_BAD_SIGNATURE) {
        handleBadSignature(&msg);  // the parser is idle again (the frame ended)
      } else if (r == MAVLINK_FRAMING_BAD_CRC) {
        // As mavlink_parse_char: drop the frame and resynchronise (a new frame may start here).
        ++rx_bad_crc_;
        p.rx_status.msg_received = MAVLINK_FRAMING_INCOMPLETE;
        p.rx_status.parse_state = MAVLINK_PARSE_STATE_IDLE;
        if (c == MAVLINK_STX) {
          p.rx_status.parse_state = MAVLINK_PARSE_STATE_GOT_STX;
          p.rx_buffer.len = 0;
          mavlink_start_checksum(&p.rx_buffer);
        }
      }
      // The parser resets parse_error when it delivers a frame (handing the count over in
      // packet_rx_drop_count); accumulate the increments.
      const uint16_t errors_now = r == MAVLINK_FRAMING_OK ? st.packet_rx_drop_count : p.rx_status.parse_error;
      if (errors_now > errors_before) rx_parse_errors_ += errors_now - errors_before;
    }
    if (n > 0 && transport_->datagrams() && impl_->rx_status.parse_state != MAVLINK_PARSE_STATE_IDLE) {
      ++rx_truncated_;  // the datagram ended inside a frame: a datagram is a unit, restart
      impl_->resetParser();
    }
    updateLink(wall);
    requestStreams(wall);
    if (wall >= next_heartbeat) {
      sendHeartbeat();
      next_heartbeat = wall + 1.0;
    }
    if (wall >= next_status) {
      publishStatus();
      next_status = wall + 0.5;
    }
  }
}

void MavlinkBridge::updateLink(double wall) {
  bool changed;
  bridge::LinkState state;
  double silence;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    changed = link_->update(wall);
    state = link_->state();
    silence = link_->silence();
  }
  if (changed) {
    if (state == bridge::LinkState::kLost)
      ROS_ERROR("mavlink_bridge: link to board %d lost (last valid message %.3f s ago, limit "
                "link_timeout %.3f s; or no heartbeat for heartbeat_timeout %.3f s): commands "
                "stopped, no odometry is published",
                board_system_id_, silence, link_params_.link_timeout, link_params_.heartbeat_timeout);
    else
      ROS_INFO("mavlink_bridge: link to board %d %s", board_system_id_, bridge::linkStateName(state));
    publishStatus();
  }
}

void MavlinkBridge::handleFrame(double wall, const void* raw) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  if (msg.sysid != board_system_id_ ||
      (board_component_id_ != 0 && msg.compid != board_component_id_)) {
    ++rx_wrong_source_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: dropped message %u from system %u component %u "
                              "(board is %d/%d)", msg.msgid, msg.sysid, msg.compid,
                              board_system_id_, board_component_id_);
    return;
  }
  std::string why;
  auto reject = [&](const std::string& w) {
    ++rx_rejected_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: board message rejected: %s", w.c_str());
  };
  switch (msg.msgid) {
    case MAVLINK_MSG_ID_HEARTBEAT: {
      mavlink_heartbeat_t hb;
      mavlink_msg_heartbeat_decode(&msg, &hb);
      ++rx_ok_;
      std::lock_guard<std::mutex> lock(mutex_);
      link_->onHeartbeat(wall, hb.base_mode, hb.custom_mode, hb.system_status);
      return;
    }
    case MAVLINK_MSG_ID_ODOMETRY: {
      mavlink_odometry_t m;
      mavlink_msg_odometry_decode(&msg, &m);
      bridge::OdometryNed o;
      o.frame_id = m.frame_id;
      o.child_frame_id = m.child_frame_id;
      o.x = m.x, o.y = m.y, o.z = m.z;
      o.q = {{m.q[0], m.q[1], m.q[2], m.q[3]}};
      o.vx = m.vx, o.vy = m.vy, o.vz = m.vz;
      o.rollspeed = m.rollspeed, o.pitchspeed = m.pitchspeed, o.yawspeed = m.yawspeed;
      bridge::VehicleStateEnu s;
      if (!bridge::decodeOdometry(o, board_limits_, &s, &why)) return reject(why);
      if (!boardTimeAccepted(m.time_usec, "ODOMETRY.time_usec")) return;
      ++rx_ok_;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        link_->onBoardMessage(wall);
        odometry_msg_wall_ = wall;
      }
      publishState(s, m.time_usec, wall);
      return;
    }
    case MAVLINK_MSG_ID_LOCAL_POSITION_NED: {
      mavlink_local_position_ned_t m;
      mavlink_msg_local_position_ned_decode(&msg, &m);
      bridge::LocalPositionNed p{m.x, m.y, m.z, m.vx, m.vy, m.vz};
      const float v[6] = {m.x, m.y, m.z, m.vx, m.vy, m.vz};
      for (int i = 0; i < 6; ++i)
        if (!std::isfinite(v[i])) return reject("LOCAL_POSITION_NED field " + std::to_string(i) + " is not finite");
      ++rx_ok_;
      bridge::AttitudePositionPairer::Pair pair;
      bool complete;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        link_->onBoardMessage(wall);
        // Paired with ATTITUDE_QUATERNION by board time (attitude_position_pairer.h), whatever
        // the order of arrival. ODOMETRY, when the board streams it, is the state instead.
        const uint64_t dropped = pairer_->skewDropped();
        complete = pairer_->addPosition(m.time_boot_ms, p, &pair);
        rx_pair_dropped_ += pairer_->skewDropped() - dropped;
        if (odometry_msg_wall_ >= 0.0 && wall - odometry_msg_wall_ <= link_params_.link_timeout) complete = false;
      }
      if (complete) publishPair(pair, wall);
      return;
    }
    case MAVLINK_MSG_ID_ATTITUDE_QUATERNION: {
      mavlink_attitude_quaternion_t m;
      mavlink_msg_attitude_quaternion_decode(&msg, &m);
      bridge::AttitudeNed a{{{m.q1, m.q2, m.q3, m.q4}}, m.rollspeed, m.pitchspeed, m.yawspeed};
      bridge::VehicleStateEnu s;  // checks the attitude's fields (the position is checked when paired)
      if (!bridge::decodeAttitudePosition(a, bridge::LocalPositionNed(), board_limits_, &s, &why)) return reject(why);
      ++rx_ok_;
      bridge::AttitudePositionPairer::Pair pair;
      bool complete = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        link_->onBoardMessage(wall);
        if (odometry_msg_wall_ >= 0.0 && wall - odometry_msg_wall_ <= link_params_.link_timeout) {
          q_W_B_ = s.q_W_B;  // ODOMETRY is the state: keep the attitude for the imu topic
          have_attitude_ = true;
          attitude_wall_ = wall;
        } else {
          const uint64_t dropped = pairer_->skewDropped();
          complete = pairer_->addAttitude(m.time_boot_ms, a, &pair);
          rx_pair_dropped_ += pairer_->skewDropped() - dropped;
        }
      }
      if (complete) publishPair(pair, wall);
      return;
    }
    case MAVLINK_MSG_ID_COMMAND_ACK: {
      mavlink_command_ack_t m;
      mavlink_msg_command_ack_decode(&msg, &m);
      ++rx_ok_;
      onCommandAck(m.command, m.result);
      return;
    }
    case MAVLINK_MSG_ID_HIGHRES_IMU: {
      mavlink_highres_imu_t m;
      mavlink_msg_highres_imu_decode(&msg, &m);
      bridge::ImuFlu imu;
      if (!bridge::decodeImu({{m.xacc, m.yacc, m.zacc}}, {{m.xgyro, m.ygyro, m.zgyro}}, board_limits_, &imu, &why))
        return reject(why);
      if (!boardTimeAccepted(m.time_usec, "HIGHRES_IMU.time_usec")) return;
      ++rx_ok_;
      sensor_msgs::ImuPtr out(new sensor_msgs::Imu);
      if (!boardStamp(m.time_usec, "HIGHRES_IMU.time_usec", &out->header.stamp)) return;
      out->header.frame_id = body_frame_;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        link_->onBoardMessage(wall);
        if (have_attitude_ && wall - attitude_wall_ <= link_params_.link_timeout) {
          out->orientation.w = q_W_B_.w();
          out->orientation.x = q_W_B_.x();
          out->orientation.y = q_W_B_.y();
          out->orientation.z = q_W_B_.z();
        } else {
          out->orientation_covariance[0] = -1.0;  // REP 145: no orientation estimate
        }
        sent_.push_back({out->header.stamp, m.time_usec, wall, false, false});
        if (sent_.size() > kSentDepth) sent_.pop_front();
      }
      out->angular_velocity.x = imu.gyro_B.x();
      out->angular_velocity.y = imu.gyro_B.y();
      out->angular_velocity.z = imu.gyro_B.z();
      out->linear_acceleration.x = imu.accel_B.x();
      out->linear_acceleration.y = imu.accel_B.y();
      out->linear_acceleration.z = imu.accel_B.z();
      imu_pub_.publish(out);
      return;
    }
    case MAVLINK_MSG_ID_ESC_STATUS: {
      mavlink_esc_status_t m;
      mavlink_msg_esc_status_decode(&msg, &m);
      if (!boardTimeAccepted(m.time_usec, "ESC_STATUS.time_usec")) return;
      const std::array<int32_t, 4> rpm{{m.rpm[0], m.rpm[1], m.rpm[2], m.rpm[3]}};
      // Twice omega_max (in rpm) is absurd for any ESC of this vehicle.
      const double max_rpm = 2.0 * curve_params_.omega_max * 60.0 / (2.0 * M_PI);
      aerial_phri::RotorSpeedsPtr out;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        Eigen::VectorXd omega = measured_;
        int updated = 0;
        if (!bridge::decodeEscStatus(m.index, rpm, motor_map_, max_rpm, &omega, &updated, &why)) {
          ++rx_rejected_;
        } else {
          ++rx_ok_;
          link_->onBoardMessage(wall);
          measured_ = omega;
          for (int i = 0; i < rotor_count_; ++i) {
            const int j = motor_map_.motor_of_rotor[i] - int(m.index);
            if (j >= 0 && j < 4) measured_seen_[i] = true;
          }
          if (updated > 0 && std::all_of(measured_seen_.begin(), measured_seen_.end(), [](bool b) { return b; })) {
            out.reset(new aerial_phri::RotorSpeeds);
            if (!boardStampLocked(m.time_usec, "ESC_STATUS.time_usec", &out->header.stamp)) return;
            out->header.frame_id = body_frame_;
            out->angular_velocities.assign(measured_.data(), measured_.data() + measured_.size());
          }
        }
      }
      if (!why.empty()) {
        AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: board message rejected: %s", why.c_str());
        return;
      }
      if (out) measured_pub_.publish(out);
      return;
    }
    default:
      ++rx_unused_;
      return;
  }
}

void MavlinkBridge::publishPair(const bridge::AttitudePositionPairer::Pair& pair, double wall) {
  bridge::VehicleStateEnu s;
  std::string why;
  if (!bridge::decodeAttitudePosition(pair.attitude, pair.position, board_limits_, &s, &why)) {
    ++rx_rejected_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: board message rejected: %s", why.c_str());
    return;
  }
  publishState(s, uint64_t(pair.attitude_ms) * 1000u, wall);  // the attitude's sample time
}

void MavlinkBridge::publishState(const bridge::VehicleStateEnu& s, uint64_t board_time_usec, double wall) {
  nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
  if (!boardStamp(board_time_usec, "state board time (ODOMETRY.time_usec or time_boot_ms)", &odom->header.stamp)) return;
  odom->header.frame_id = world_frame_;
  odom->child_frame_id = body_frame_;
  odom->pose.pose.position.x = s.p_W.x();
  odom->pose.pose.position.y = s.p_W.y();
  odom->pose.pose.position.z = s.p_W.z();
  odom->pose.pose.orientation.w = s.q_W_B.w();
  odom->pose.pose.orientation.x = s.q_W_B.x();
  odom->pose.pose.orientation.y = s.q_W_B.y();
  odom->pose.pose.orientation.z = s.q_W_B.z();
  odom->twist.twist.linear.x = s.v_B.x();
  odom->twist.twist.linear.y = s.v_B.y();
  odom->twist.twist.linear.z = s.v_B.z();
  odom->twist.twist.angular.x = s.omega_B.x();
  odom->twist.twist.angular.y = s.omega_B.y();
  odom->twist.twist.angular.z = s.omega_B.z();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    q_W_B_ = s.q_W_B;
    have_attitude_ = true;
    attitude_wall_ = wall;
    sent_.push_back({odom->header.stamp, board_time_usec, wall, true, false});
    if (sent_.size() > kSentDepth) sent_.pop_front();
  }
  odom_pub_.publish(odom);
  if (tf_) {
    geometry_msgs::TransformStamped t;
    t.header = odom->header;
    t.child_frame_id = body_frame_;
    t.transform.translation.x = s.p_W.x();
    t.transform.translation.y = s.p_W.y();
    t.transform.translation.z = s.p_W.z();
    t.transform.rotation = odom->pose.pose.orientation;
    tf_->sendTransform(t);
  }
}

bool MavlinkBridge::boardStamp(uint64_t board_usec, const char* field, ros::Time* stamp) {
  std::lock_guard<std::mutex> lock(mutex_);
  return boardStampLocked(board_usec, field, stamp);
}

bool MavlinkBridge::boardTimeAccepted(uint64_t board_usec, const char* field) {
  // ros::Time holds uint32 seconds: 4294967295 s = 4.29e15 us.
  constexpr uint64_t kMaxRosTimeUsec = 4294967295ull * 1000000ull;
  const uint64_t limit = stamps_ == Stamps::kBoard ? kMaxRosTimeUsec : bridge::BoardClock::kMaxBoardUsec;
  if (stamps_ == Stamps::kArrival || board_usec <= limit) return true;
  ++rx_rejected_;
  AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: board message rejected: %s = %llu us exceeds %llu us "
                            "(not a boot or UNIX time; ~stamps %s)", field,
                            static_cast<unsigned long long>(board_usec), static_cast<unsigned long long>(limit),
                            stamps_ == Stamps::kBoard ? "board" : "synced");
  return false;
}

bool MavlinkBridge::boardStampLocked(uint64_t board_usec, const char* field, ros::Time* stamp) {
  const ros::Time now = ros::Time::now();
  if (!boardTimeAccepted(board_usec, field)) return false;
  switch (stamps_) {
    case Stamps::kBoard:
      stamp->fromNSec(board_usec * 1000u);
      return true;
    case Stamps::kArrival:
      *stamp = now;
      return true;
    case Stamps::kSynced: break;
  }
  int64_t host_ns = 0;
  if (!clock_->toHostNs(board_usec, static_cast<int64_t>(now.toNSec()), &host_ns)) return false;  // checked above
  // Integer nanoseconds: never ahead of `now` (board_clock.h). A stamp before 1970 + 1 ns is 1 ns.
  if (host_ns > 0) stamp->fromNSec(static_cast<uint64_t>(host_ns));
  else *stamp = ros::Time(0, 1);
  return true;
}

// --- command side ---------------------------------------------------------------------------

bool MavlinkBridge::admitCommand(const std::string& publisher, const ros::Time& stamp,
                                 uint64_t* board_time_usec, double* wall_received) {
  if (!command_source_.empty() && publisher != command_source_) {
    ++tx_foreign_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: command from %s ignored (~command_source is %s)",
                              publisher.c_str(), command_source_.c_str());
    return false;
  }
  const double wall = wallNow();
  std::lock_guard<std::mutex> lock(mutex_);
  // The receive thread re-evaluates the link at least every 5 ms (its poll timeout).
  if (!link_->commandsAllowed()) {
    ++tx_blocked_;
    return false;
  }
  for (auto it = sent_.rbegin(); it != sent_.rend(); ++it) {
    if (it->stamp == stamp) {
      if (wall - it->wall_received > command_max_age_) break;
      *board_time_usec = it->board_time_usec;
      *wall_received = it->wall_received;
      // States published before this one and after the last answered one that no command
      // answered: a controller that skipped them, or commands lost on the way (status
      // states_unanswered; cmd_lost counts the losses that header.seq reveals).
      if (stamp > last_answered_) {
        for (auto older = it; older != sent_.rend(); ++older) {
          if (older->stamp <= last_answered_ || older->answered) break;
          if (older->state && older->stamp < stamp) ++states_unanswered_;
          older->answered = true;
        }
        last_answered_ = stamp;
      }
      return true;
    }
  }
  ++tx_stale_;
  AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: command stamped %.6f answers no state published in "
                            "the last %.3f s: dropped", stamp.toSec(), command_max_age_);
  return false;
}

void MavlinkBridge::noteCommandSeq(const std::string& publisher, uint32_t seq) {
  ++cmd_received_;
  if (seq == 0) return;  // intra-process (nodelet) or not set: no sequence to check
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = command_seq_.find(publisher);
  if (it != command_seq_.end() && seq > it->second + 1) {
    const uint32_t lost = seq - it->second - 1;
    cmd_lost_ += lost;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: %u command(s) from %s lost before the bridge saw them "
                              "(header.seq %u after %u; the subscriber queue ~command_queue_size %d "
                              "overflowed or the link dropped them); status cmd_lost", lost,
                              publisher.c_str(), seq, it->second, command_queue_size_);
  }
  command_seq_[publisher] = seq;
}

void MavlinkBridge::onMotorCommand(const ros::MessageEvent<const aerial_phri::RotorSpeeds>& event) {
  const aerial_phri::RotorSpeeds& cmd = *event.getConstMessage();
  noteCommandSeq(event.getPublisherName(), cmd.header.seq);
  const Eigen::VectorXd omega = Eigen::Map<const Eigen::VectorXd>(cmd.angular_velocities.data(),
                                                                 cmd.angular_velocities.size());
  std::array<float, 8> controls;
  std::string why;
  if (!bridge::encodeMotorCommand(omega, motor_map_, *curve_, &controls, &why)) {
    ++tx_rejected_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: motor_speed/command rejected: %s", why.c_str());
    return;
  }
  uint64_t board_time = 0;
  double received = 0.0;
  if (!admitCommand(event.getPublisherName(), cmd.header.stamp, &board_time, &received)) return;
  mavlink_message_t msg;
  {
    std::lock_guard<std::mutex> lock(impl_->tx_mutex);
    impl_->refreshTxTimestamp();
    mavlink_msg_set_actuator_control_target_pack_status(
        system_id_, component_id_, &impl_->tx_status, &msg, board_time, actuator_group_,
        board_system_id_, board_component_id_ == 0 ? 1 : board_component_id_, controls.data());
  }
  if (sendMessage(&msg)) {
    ++tx_commands_;
    std::lock_guard<std::mutex> lock(mutex_);
    if (latency_s_.size() < kLatencySamples) latency_s_.push_back(wallNow() - received);
  }
}

void MavlinkBridge::onAttitudeCommand(const ros::MessageEvent<const aerial_phri::AttitudeThrust>& event) {
  const aerial_phri::AttitudeThrust& cmd = *event.getConstMessage();
  noteCommandSeq(event.getPublisherName(), cmd.header.seq);
  const Eigen::Quaterniond q(cmd.orientation.w, cmd.orientation.x, cmd.orientation.y, cmd.orientation.z);
  const Eigen::Vector3d rate(cmd.body_rate.x, cmd.body_rate.y, cmd.body_rate.z);
  const Eigen::Vector3d force(cmd.thrust.x, cmd.thrust.y, cmd.thrust.z);
  bridge::AttitudeTargetNed t;
  std::string why;
  if (!bridge::encodeAttitudeCommand(q, rate, force, *curve_, attitude_limits_, &t, &why)) {
    ++tx_rejected_;
    AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: command/attitude_thrust rejected: %s", why.c_str());
    return;
  }
  uint64_t board_time = 0;
  double received = 0.0;
  if (!admitCommand(event.getPublisherName(), cmd.header.stamp, &board_time, &received)) return;
  // thrust_body set: the board uses the 3-D thrust (fully actuated); else the collective thrust.
  const uint8_t type_mask = use_thrust_body_ ? ATTITUDE_TARGET_TYPEMASK_THRUST_BODY_SET : 0;
  mavlink_message_t msg;
  {
    std::lock_guard<std::mutex> lock(impl_->tx_mutex);
    impl_->refreshTxTimestamp();
    mavlink_msg_set_attitude_target_pack_status(
        system_id_, component_id_, &impl_->tx_status, &msg, static_cast<uint32_t>(board_time / 1000u),
        board_system_id_, board_component_id_ == 0 ? 1 : board_component_id_, type_mask, t.q.data(),
        t.body_rate[0], t.body_rate[1], t.body_rate[2], t.thrust, t.thrust_body.data());
  }
  if (sendMessage(&msg)) {
    ++tx_commands_;
    std::lock_guard<std::mutex> lock(mutex_);
    if (latency_s_.size() < kLatencySamples) latency_s_.push_back(wallNow() - received);
  }
}

void MavlinkBridge::sendHeartbeat() {
  mavlink_message_t msg;
  {
    std::lock_guard<std::mutex> lock(impl_->tx_mutex);
    impl_->refreshTxTimestamp();
    mavlink_msg_heartbeat_pack_status(system_id_, component_id_, &impl_->tx_status, &msg,
                                      MAV_TYPE_ONBOARD_CONTROLLER, MAV_AUTOPILOT_INVALID, 0, 0,
                                      MAV_STATE_ACTIVE);
  }
  if (sendMessage(&msg)) ++tx_heartbeats_;
}

bool MavlinkBridge::sendMessage(const void* raw) {
  uint8_t buf[MAVLINK_MAX_PACKET_LEN];
  const uint16_t len = mavlink_msg_to_send_buffer(buf, static_cast<const mavlink_message_t*>(raw));
  if (!transport_->write(buf, len)) {
    ++tx_errors_;
    return false;
  }
  return true;
}

void MavlinkBridge::handleBadSignature(const void* raw) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  const char* what;
  if (!(msg.incompat_flags & MAVLINK_IFLAG_SIGNED)) {
    ++rx_unsigned_;
    what = "unsigned";
  } else {
    switch (impl_->rx_signing.last_status) {
      case MAVLINK_SIGNING_STATUS_REPLAY:
        ++rx_replayed_;
        what = "replayed (timestamp not newer than the last of its sysid/compid/link_id stream)";
        break;
      case MAVLINK_SIGNING_STATUS_OLD_TIMESTAMP:
        ++rx_replayed_;
        what = "too old (a new stream's timestamp more than 1 min behind ours)";
        break;
      case MAVLINK_SIGNING_STATUS_TOO_MANY_STREAMS:
        ++rx_forged_;
        what = "from too many signing streams (16)";
        break;
      default:
        ++rx_forged_;
        what = "forged (signature does not match the key)";
        break;
    }
  }
  AERIAL_PHRI_WARN_THROTTLE(1.0, "mavlink_bridge: signing: dropped a %s frame (message %u from %u/%u); "
                            "~signing/require_incoming is on; status rx_unsigned %llu rx_forged %llu "
                            "rx_replayed %llu", what, msg.msgid, msg.sysid, msg.compid,
                            static_cast<unsigned long long>(rx_unsigned_.load()),
                            static_cast<unsigned long long>(rx_forged_.load()),
                            static_cast<unsigned long long>(rx_replayed_.load()));
}

void MavlinkBridge::requestStreams(double wall) {
  if (!streams_request_ || streams_.empty()) return;
  bool healthy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    healthy = link_->state() == bridge::LinkState::kHealthy;
  }
  if (!healthy) {  // ask again when the link is back (a rebooted board forgets the intervals)
    for (StreamRequest& r : streams_) r = StreamRequest{r.name, r.msgid, r.rate_hz};
    return;
  }
  for (StreamRequest& r : streams_) {  // one request in flight at a time: COMMAND_ACK names no message
    if (r.done) continue;
    if (r.sent_wall >= 0.0 && wall - r.sent_wall < streams_ack_timeout_) return;  // waiting
    if (r.tries >= streams_retries_) {
      r.done = true;
      ++streams_unanswered_;
      ROS_WARN("mavlink_bridge: no COMMAND_ACK for SET_MESSAGE_INTERVAL %s (%d tries, ~streams/ack_timeout "
               "%.2f s): the board may ignore it; check that it streams %s, or set ~streams/request false",
               r.name.c_str(), r.tries, streams_ack_timeout_, r.name.c_str());
      continue;
    }
    mavlink_message_t msg;
    // MAV_CMD_SET_MESSAGE_INTERVAL: param1 message id, param2 interval us (-1: stop the stream).
    const float interval_us = r.rate_hz > 0.0 ? static_cast<float>(1e6 / r.rate_hz) : -1.0f;
    {
      std::lock_guard<std::mutex> lock(impl_->tx_mutex);
      impl_->refreshTxTimestamp();
      mavlink_msg_command_long_pack_status(system_id_, component_id_, &impl_->tx_status, &msg, board_system_id_,
                                           board_component_id_ == 0 ? 1 : board_component_id_,
                                           MAV_CMD_SET_MESSAGE_INTERVAL, static_cast<uint8_t>(r.tries),
                                           static_cast<float>(r.msgid), interval_us, 0, 0, 0, 0, 0);
    }
    sendMessage(&msg);
    ++r.tries;
    r.sent_wall = wall;
    return;
  }
}

void MavlinkBridge::onCommandAck(uint16_t command, uint8_t result) {
  if (command != MAV_CMD_SET_MESSAGE_INTERVAL) return;
  for (StreamRequest& r : streams_) {  // the one in flight (receive thread, as requestStreams)
    if (r.done || r.sent_wall < 0.0) continue;
    if (result == MAV_RESULT_IN_PROGRESS) return;
    if (result == MAV_RESULT_TEMPORARILY_REJECTED) {
      r.sent_wall = -1.0;  // ask again (counts a try)
      return;
    }
    r.done = true;
    if (result == MAV_RESULT_ACCEPTED) {
      ++streams_accepted_;
      ROS_INFO("mavlink_bridge: board streams %s at %.1f Hz (SET_MESSAGE_INTERVAL accepted)", r.name.c_str(), r.rate_hz);
    } else {
      ++streams_refused_;
      ROS_WARN("mavlink_bridge: board refused SET_MESSAGE_INTERVAL %s at %.1f Hz (COMMAND_ACK %s = %u): it "
               "keeps its own rate; configure the stream on the board (PX4: mavlink stream -s %s -r %.0f) "
               "or set ~streams/request false", r.name.c_str(), r.rate_hz, mavResultName(result), result,
               r.name.c_str(), r.rate_hz);
    }
    return;
  }
}

std::string MavlinkBridge::statusText() {
  std::ostringstream s;
  std::lock_guard<std::mutex> lock(mutex_);
  s << "link=" << bridge::linkStateName(link_->state()) << " armed=" << (link_->armed() ? 1 : 0)
    << " losses=" << link_->lossCount() << " rx_ok=" << rx_ok_ << " rx_bad_crc=" << rx_bad_crc_
    << " rx_parse_errors=" << rx_parse_errors_ << " rx_wrong_source=" << rx_wrong_source_
    << " rx_rejected=" << rx_rejected_ << " rx_unused=" << rx_unused_
    << " tx_commands=" << tx_commands_ << " tx_blocked=" << tx_blocked_
    << " tx_rejected=" << tx_rejected_ << " tx_stale=" << tx_stale_ << " tx_foreign=" << tx_foreign_
    << " tx_heartbeats=" << tx_heartbeats_ << " tx_errors=" << tx_errors_
    << " clock_resyncs=" << clock_->resyncs() << " rx_truncated=" << rx_truncated_
    << " rx_unsigned=" << rx_unsigned_ << " rx_forged=" << rx_forged_ << " rx_replayed=" << rx_replayed_
    << " rx_pair_dropped=" << rx_pair_dropped_ << " rx_pair_superseded=" << pairer_->superseded()
    << " cmd_received=" << cmd_received_ << " cmd_lost=" << cmd_lost_
    << " states_unanswered=" << states_unanswered_ << " signing=" << (signing_key_file_.empty() ? 0 : 1)
    << " streams_accepted=" << streams_accepted_ << " streams_refused=" << streams_refused_
    << " streams_unanswered=" << streams_unanswered_;
  char lat[96];
  std::snprintf(lat, sizeof(lat), " latency_samples=%zu latency_p50_us=%.1f latency_p99_us=%.1f",
                latency_s_.size(), 1e6 * percentile(latency_s_, 0.5), 1e6 * percentile(latency_s_, 0.99));
  s << lat;
  return s.str();
}

void MavlinkBridge::publishStatus() {
  std_msgs::StringPtr m(new std_msgs::String);
  m->data = statusText();
  status_pub_.publish(m);
}

}  // namespace aerial_phri
