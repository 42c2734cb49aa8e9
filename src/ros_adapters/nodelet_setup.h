// What the onboard nodelets set up the same way: the start-up check that refuses a wrong
// configuration before anything is advertised, the dynamic_reconfigure server, the 10 Hz
// diagnostics updater and the rates of counters between two of its updates.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/thread/recursive_mutex.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ros_adapters/config_check_ros.h"

namespace pole_quad {
namespace nodelets_ros {

// A nodelet whose configuration is checked before start() runs: a wrong value is logged FATAL
// naming it (refuseToStart), and then nothing is advertised or subscribed, no port opened and
// no thread started. The standalone shells in src/nodes/ run the same ConfigErrors.
template <std::vector<std::string> (*ConfigErrors)(const ros::NodeHandle&)>
class CheckedNodelet : public nodelet::Nodelet {
 protected:
  virtual void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) = 0;

 private:
  void onInit() final {
    if (refuseToStart(getName(), ConfigErrors(getPrivateNodeHandle()))) return;
    start(getNodeHandle(), getPrivateNodeHandle());
  }
};

// A dynamic_reconfigure server in the private namespace with a mutex of its own (as
// image_pipeline's nodelets), so that its callback may take the nodelet's mutex.
template <class Config>
class ReconfigureServer {
 public:
  // on_change(Config&, uint32_t level) runs at once with the initial values, then at each change.
  template <class F>
  void start(const ros::NodeHandle& pnh, F on_change) {
    server_ = std::make_unique<dynamic_reconfigure::Server<Config>>(mutex_, pnh);
    server_->setCallback(on_change);
  }

 private:
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
};

// A diagnostic_updater::Updater updated every 0.1 s by a timer of the node handle.
class PeriodicDiagnostics {
 public:
  // The first task is added before the timer runs; more may be added to the returned updater.
  template <class T>
  diagnostic_updater::Updater& start(
      ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name,
      const std::string& hardware_id, const std::string& task, T* owner,
      void (T::*diagnose)(diagnostic_updater::DiagnosticStatusWrapper&)) {
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, name);
    updater_->setHardwareID(hardware_id);
    updater_->add(task, owner, diagnose);
    timer_ =
        nh.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) { updater_->update(); });
    return *updater_;
  }
  void stop() { timer_.stop(); }

 private:
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::Timer timer_;
};

// The wall time between two diagnostics updates, and counters' rates over it. begin() at the
// start of each update; the first update has no span, and every rate is 0 there.
class DiagnosticsSpan {
 public:
  void begin() {
    first_ = last_.isZero();
    now_ = ros::WallTime::now();
    span_s_ = first_ ? 0.0 : (now_ - last_).toSec();
    last_ = now_;
  }
  bool first() const { return first_; }
  double seconds() const { return span_s_; }
  const ros::WallTime& now() const { return now_; }
  double perSecond(double n) const { return span_s_ > 0.0 ? n / span_s_ : 0.0; }
  // The growth of `count` since the previous update, per second; *last keeps it for the next.
  double rate(uint64_t count, uint64_t* last) const {
    const double r = perSecond(static_cast<double>(count - *last));
    *last = count;
    return r;
  }

 private:
  ros::WallTime last_, now_;
  double span_s_ = 0.0;
  bool first_ = true;
};

}  // namespace nodelets_ros
}  // namespace pole_quad
