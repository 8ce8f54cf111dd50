// multirotor_sim as a nodelet: shares a manager (zero-copy, in-process hops) with participants.
#include <memory>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "multirotor_sim.h"

namespace aerial_phri {

class MultirotorSimNodelet : public nodelet::Nodelet {
 public:
  ~MultirotorSimNodelet() override {
    if (sim_) sim_->stop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    try {
      sim_ = std::make_unique<MultirotorSim>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("multirotor_sim: %s", e.what());
      throw;
    }
    // The loop owns its thread and callback queue; onInit must return.
    // A run stopped by a fault (a required participant stopped answering, logged by the sim)
    // shuts the manager down, so a roslaunch with required="true" ends.
    thread_ = std::thread([this] {
      if (!sim_->run()) ros::requestShutdown();
    });
  }
  std::unique_ptr<MultirotorSim> sim_;
  std::thread thread_;
};

}  // namespace aerial_phri

PLUGINLIB_EXPORT_CLASS(aerial_phri::MultirotorSimNodelet, nodelet::Nodelet)
