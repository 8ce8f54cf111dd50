// board_emulator (test helper): the aerial_phri simulator behind MAVLink, as a flight board would
// be. It turns the simulated vehicle's odometry / imu / motor_speed/measured (namespace ~sim_ns)
// into ODOMETRY (LOCAL_NED / BODY_FRD), HIGHRES_IMU and ESC_STATUS, sends an armed HEARTBEAT at
// 5 Hz, and turns commands back into rotor speeds for the simulator, so
//   controller -> bridge -> MAVLink/UDP -> emulator -> simulator -> emulator -> MAVLink -> bridge.
// Two command levels, as a PX4 board takes them:
//   - motor: SET_ACTUATOR_CONTROL_TARGET -> rotor speeds through the same thrust curve and motor
//     map as the bridge's config;
//   - attitude (when ~urdf is set): SET_ATTITUDE_TARGET (q, body rates, thrust or thrust_body per
//     type_mask) -> the PX4-shaped attitude P, rate PID and allocation of
//     include/aerial_phri/board/flight_board.h (parameters ~board_config, a config/board_*.yaml,
//     then ~board/<PX4 name> overrides), run once per state on the simulated state the command
//     answers (the odometry the board sent), with ~thrust_curve/max_thrust as the bridge's.
// Board time is the simulator's time, so the emulator can be the simulator's lockstep participant:
// its answer to t_k is the command the bridge sent for the state t_k (SET_ATTITUDE_TARGET carries
// time_boot_ms: the state is found by its millisecond).
#include <atomic>
#include <cmath>
#include <deque>
#include <mutex>
#include <thread>

#include <aerial_phri/RotorSpeeds.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include <aerial_phri/mavlink.h>

#include "aerial_phri/board/attitude_target.h"
#include "aerial_phri/board/flight_board.h"
#include "aerial_phri/bridge/frame_conversions.h"
#include "aerial_phri/bridge/thrust_curve.h"
#include "aerial_phri/model/urdf_loader.h"
#include "../../../src/bridge/mavlink_transport.h"

namespace {

using namespace aerial_phri;

class BoardEmulator {
 public:
  BoardEmulator(ros::NodeHandle nh, ros::NodeHandle pnh) {
    std::string sim_ns = pnh.param<std::string>("sim_ns", "sim_hex");
    UdpEndpoints udp;
    udp.bind_port = pnh.param("udp/bind_port", 14580);
    udp.remote_port = pnh.param("udp/remote_port", 14540);
    pnh.getParam("motor_map", map_);
    bridge::ThrustCurveParams cp;
    cp.omega_max = pnh.param("thrust_curve/omega_max", 754.0);
    cp.model_factor = pnh.param("thrust_curve/model_factor", 1.0);
    cp.max_thrust = pnh.param("thrust_curve/max_thrust", 0.0);
    curve_.reset(new bridge::ThrustCurve(cp));
    esc_every_ = pnh.param("esc_every", 5);
    mav_type_ = pnh.param("mav_type", static_cast<int>(MAV_TYPE_HEXAROTOR));
    setupAttitudeLevel(pnh);
    transport_ = openUdpTransport(udp);
    command_pub_ = nh.advertise<aerial_phri::RotorSpeeds>(sim_ns + "/motor_speed/command", 10);
    odom_sub_ = nh.subscribe(sim_ns + "/odometry", 10, &BoardEmulator::onOdometry, this, ros::TransportHints().tcpNoDelay());
    imu_sub_ = nh.subscribe(sim_ns + "/imu", 10, &BoardEmulator::onImu, this, ros::TransportHints().tcpNoDelay());
    measured_sub_ = nh.subscribe(sim_ns + "/motor_speed/measured", 10, &BoardEmulator::onMeasured, this,
                                 ros::TransportHints().tcpNoDelay());
    heartbeat_ = nh.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) { heartbeat(); });
    thread_ = std::thread([this] { receive(); });
  }
  ~BoardEmulator() {
    running_ = false;
    thread_.join();
    if (board_)
      ROS_INFO("board_emulator: %llu attitude targets flown, %llu rejected, %llu without their state",
               static_cast<unsigned long long>(attitude_ok_), static_cast<unsigned long long>(attitude_rejected_),
               static_cast<unsigned long long>(attitude_unmatched_));
  }

 private:
  struct StoredState {
    uint64_t stamp_ns;
    board::BoardState state;
  };

  // The attitude level: the board's airframe (URDF), its PX4-named parameters, its thrust curve.
  void setupAttitudeLevel(ros::NodeHandle& pnh) {
    std::string urdf;
    if (!pnh.getParam("urdf", urdf) || urdf.empty()) return;  // motor level only
    const std::string err = curve_->params().validate(pnh.resolveName("thrust_curve"), true);
    if (!err.empty()) throw std::runtime_error(err);
    const VehicleParams model = loadVehicleFromUrdfFile(urdf);
    board::BoardParams params;
    std::string file;
    if (pnh.getParam("board_config", file)) {
      const std::string e = board::loadBoardParams(file, &params);
      if (!e.empty()) throw std::runtime_error(pnh.resolveName("board_config") + ": " + e);
    }
    for (const auto& entry : board::BoardParams::entries()) {
      double v;
      std::string why;
      if (pnh.getParam(std::string("board/") + entry.name, v) && !params.set(entry.name, v, &why))
        throw std::runtime_error(pnh.resolveName("board") + "/" + why);
    }
    const std::string invalid = params.validate(pnh.resolveName("board") + "/");
    if (!invalid.empty()) throw std::runtime_error(invalid);
    target_limits_.max_body_rate = pnh.param("attitude/max_body_rate", target_limits_.max_body_rate);
    board_.reset(new board::FlightBoard(model, params));
    ROS_INFO("board_emulator: attitude level on (%s, %d rotors, MC_ROLL_P %.2f, MC_ROLLRATE_P %.2f, "
             "MC_YAW_WEIGHT %.2f, max_thrust %.2f N)", model.name.c_str(), model.n(), params.attitude_p.x(),
             params.rate_p.x(), params.yaw_weight, curve_->params().max_thrust);
  }

  static uint64_t usec(const ros::Time& t) { return t.toNSec() / 1000u; }

  void send(mavlink_message_t* msg) {
    uint8_t buf[MAVLINK_MAX_PACKET_LEN];
    const uint16_t len = mavlink_msg_to_send_buffer(buf, msg);
    transport_->write(buf, len);
  }

  void heartbeat() {
    std::lock_guard<std::mutex> lock(tx_mutex_);
    mavlink_message_t m;
    mavlink_msg_heartbeat_pack_status(1, 1, &tx_, &m, static_cast<uint8_t>(mav_type_), MAV_AUTOPILOT_PX4,
                                      MAV_MODE_FLAG_SAFETY_ARMED | MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                                      6u << 16, MAV_STATE_ACTIVE);
    send(&m);
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& o) {
    const auto& p = o->pose.pose.position;
    const auto& q = o->pose.pose.orientation;
    const auto& v = o->twist.twist.linear;
    const auto& w = o->twist.twist.angular;
    const Eigen::Vector3d p_NED = bridge::enuToNed({p.x, p.y, p.z});
    const Eigen::Quaterniond q_NED_FRD = bridge::attitudeToNedFrd(Eigen::Quaterniond(q.w, q.x, q.y, q.z));
    const Eigen::Vector3d v_FRD = bridge::fluToFrd({v.x, v.y, v.z}), w_FRD = bridge::fluToFrd({w.x, w.y, w.z});
    const float qf[4] = {float(q_NED_FRD.w()), float(q_NED_FRD.x()), float(q_NED_FRD.y()), float(q_NED_FRD.z())};
    float cov[21] = {NAN};
    if (board_) {  // the board's estimate for this stamp, before the bridge can answer it
      StoredState st;
      st.stamp_ns = o->header.stamp.toNSec();
      st.state.q_W_B = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
      st.state.omega_B = Eigen::Vector3d(w.x, w.y, w.z);
      std::lock_guard<std::mutex> lock(state_mutex_);
      states_.push_back(st);
      if (states_.size() > 256) states_.pop_front();
    }
    std::lock_guard<std::mutex> lock(tx_mutex_);
    mavlink_message_t m;
    mavlink_msg_odometry_pack_status(1, 1, &tx_, &m, usec(o->header.stamp), 1, 12, p_NED.x(), p_NED.y(), p_NED.z(), qf,
                                     v_FRD.x(), v_FRD.y(), v_FRD.z(), w_FRD.x(), w_FRD.y(), w_FRD.z(), cov, cov, 0, 0, 100);
    send(&m);
  }

  void onImu(const sensor_msgs::ImuConstPtr& i) {
    const auto& a = i->linear_acceleration;
    const auto& g = i->angular_velocity;
    const Eigen::Vector3d a_FRD = bridge::fluToFrd({a.x, a.y, a.z}), g_FRD = bridge::fluToFrd({g.x, g.y, g.z});
    std::lock_guard<std::mutex> lock(tx_mutex_);
    mavlink_message_t m;
    mavlink_msg_highres_imu_pack_status(1, 1, &tx_, &m, usec(i->header.stamp), a_FRD.x(), a_FRD.y(), a_FRD.z(),
                                        g_FRD.x(), g_FRD.y(), g_FRD.z(), 0, 0, 0, 1013, 0, 0, 20, 0x3f, 0);
    send(&m);
  }

  void onMeasured(const aerial_phri::RotorSpeedsConstPtr& r) {
    if (++measured_count_ % esc_every_ != 0) return;
    int32_t rpm[8] = {0};
    for (size_t i = 0; i < r->angular_velocities.size() && i < map_.size(); ++i)
      rpm[map_[i]] = static_cast<int32_t>(std::lround(r->angular_velocities[i] * 60.0 / (2.0 * M_PI)));
    const float zero[4] = {0, 0, 0, 0};
    std::lock_guard<std::mutex> lock(tx_mutex_);
    for (int first = 0; first < static_cast<int>(map_.size()); first += 4) {
      mavlink_message_t m;
      mavlink_msg_esc_status_pack_status(1, 1, &tx_, &m, first, usec(r->header.stamp), rpm + first, zero, zero);
      send(&m);
    }
  }

  void receive() {
    uint8_t buf[2048];
    mavlink_message_t rxbuf{}, msg;
    mavlink_status_t rx{}, st;
    while (running_ && ros::ok()) {
      const long n = transport_->read(buf, sizeof(buf), 20);
      for (long k = 0; k < n; ++k) {
        if (mavlink_frame_char_buffer(&rxbuf, &rx, buf[k], &msg, &st) != MAVLINK_FRAMING_OK) continue;
        if (msg.msgid == MAVLINK_MSG_ID_SET_ATTITUDE_TARGET) {
          onAttitudeTarget(msg);
          continue;
        }
        if (msg.msgid != MAVLINK_MSG_ID_SET_ACTUATOR_CONTROL_TARGET) continue;
        mavlink_set_actuator_control_target_t c;
        mavlink_msg_set_actuator_control_target_decode(&msg, &c);
        aerial_phri::RotorSpeedsPtr out(new aerial_phri::RotorSpeeds);
        // The answer to the simulator's state t_k: the bridge echoes the board time of the state
        // its command answers (lockstep needs exactly t_k).
        out->header.stamp.fromNSec(c.time_usec * 1000u);
        for (int motor : map_) out->angular_velocities.push_back(curve_->omegaFromNormalised(c.controls[motor]));
        command_pub_.publish(out);
      }
    }
  }

  // SET_ATTITUDE_TARGET -> the board's attitude level on the state it answers -> rotor speeds.
  void onAttitudeTarget(const mavlink_message_t& msg) {
    if (!board_) {
      ROS_WARN_THROTTLE(1.0, "board_emulator: SET_ATTITUDE_TARGET dropped: attitude level off (set ~urdf)");
      return;
    }
    mavlink_set_attitude_target_t c;
    mavlink_msg_set_attitude_target_decode(&msg, &c);
    bridge::AttitudeTargetNed t;
    t.q = {{c.q[0], c.q[1], c.q[2], c.q[3]}};
    t.body_rate = {{c.body_roll_rate, c.body_pitch_rate, c.body_yaw_rate}};
    t.thrust = c.thrust;
    t.thrust_body = {{c.thrust_body[0], c.thrust_body[1], c.thrust_body[2]}};
    board::AttitudeSetpoint sp;
    std::string why;
    if (!board::decodeAttitudeTarget(t, c.type_mask, *curve_, target_limits_, &sp, &why)) {
      ++attitude_rejected_;
      ROS_WARN_THROTTLE(1.0, "board_emulator: SET_ATTITUDE_TARGET rejected: %s", why.c_str());
      return;
    }
    // The state this command answers: the newest stored one in that millisecond.
    StoredState found{0, {}};
    bool have = false;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      for (auto it = states_.rbegin(); it != states_.rend(); ++it) {
        if (it->stamp_ns / 1000000u == c.time_boot_ms) {
          found = *it;
          have = true;
          break;
        }
      }
    }
    if (!have) {
      ++attitude_unmatched_;
      ROS_WARN_THROTTLE(1.0, "board_emulator: SET_ATTITUDE_TARGET time_boot_ms %u answers no state sent: dropped",
                        c.time_boot_ms);
      return;
    }
    // Board cycle time = the time between the states flown (0 for the first or a repeated one).
    const double dt = have_last_ && found.stamp_ns > last_stamp_ns_ ? 1e-9 * double(found.stamp_ns - last_stamp_ns_) : 0.0;
    board_->setState(found.state);
    board_->setSetpoint(sp);
    if (!board_->update(dt)) {
      ++attitude_rejected_;
      ROS_WARN_THROTTLE(1.0, "board_emulator: attitude level refused the cycle: %s", board_->rejectReason().c_str());
      return;
    }
    ++attitude_ok_;
    last_stamp_ns_ = found.stamp_ns;
    have_last_ = true;
    aerial_phri::RotorSpeedsPtr out(new aerial_phri::RotorSpeeds);
    out->header.stamp.fromNSec(found.stamp_ns);
    const Eigen::VectorXd& omega = board_->rotorSpeeds();
    out->angular_velocities.assign(omega.data(), omega.data() + omega.size());
    command_pub_.publish(out);
  }

  std::unique_ptr<board::FlightBoard> board_;
  board::AttitudeTargetLimits target_limits_;
  std::mutex state_mutex_;
  std::deque<StoredState> states_;
  uint64_t last_stamp_ns_ = 0;
  bool have_last_ = false;
  uint64_t attitude_ok_ = 0, attitude_rejected_ = 0, attitude_unmatched_ = 0;
  int mav_type_ = MAV_TYPE_HEXAROTOR;
  std::vector<int> map_{0, 1, 2, 3, 4, 5};
  std::unique_ptr<bridge::ThrustCurve> curve_;
  std::unique_ptr<MavlinkTransport> transport_;
  std::mutex tx_mutex_;
  mavlink_status_t tx_{};
  int esc_every_ = 5;
  uint64_t measured_count_ = 0;
  ros::Publisher command_pub_;
  ros::Subscriber odom_sub_, imu_sub_, measured_sub_;
  ros::WallTimer heartbeat_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "board_emulator");
  ros::NodeHandle nh, pnh("~");
  try {
    BoardEmulator emulator(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {  // a bad parameter: named in the message
    ROS_FATAL("board_emulator: %s", e.what());
    return 1;
  }
  return 0;
}
