#include "pole_quad/sim/simulated_flight_ctrl.h"

#include <algorithm>
#include <cmath>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/frame_codec.h"

namespace pole_quad {
namespace sim {

namespace mk = pole_quad::mikrokopter;

namespace {
mk::StreamDecoderParams fcDecoderParams() {
  mk::StreamDecoderParams p;
  p.accepted_commands = mk::kCommandsToFlightCtrl;
  p.max_frame_bytes = 150;  // the firmware's receive buffer
  return p;
}
constexpr double kPi = 3.14159265358979323846;
}  // namespace

SimulatedFlightCtrl::SimulatedFlightCtrl(const SimulatedFlightCtrlParams& params)
    : params_(params),
      decoder_(fcDecoderParams()),
      roll_(params.attitude),
      pitch_(params.attitude),
      rng_(params.seed) {
  rc_.gas = params.rc_throttle_stick;
  decoder_.setFrameHandler([this](const mk::Frame& f, std::size_t) { onFrame(f, rx_t_); });
}

void SimulatedFlightCtrl::resetLink() {
  decoder_.reset();
  debug_interval_s_ = 0.0;
  replies_.clear();
}

void SimulatedFlightCtrl::injectGarbage(std::size_t n) {
  if (garbage_pending_ == 0) garbage_ready_t_ = model_t_;
  garbage_pending_ += n;
}
void SimulatedFlightCtrl::injectBadCrc(int n) { bad_crc_pending_ += std::max(0, n); }
void SimulatedFlightCtrl::injectTruncated(int n) { truncated_pending_ += std::max(0, n); }
void SimulatedFlightCtrl::hang(double until_s) { hang_until_s_ = until_s; }
void SimulatedFlightCtrl::setByteCorruption(double p) {
  corrupt_probability_ = std::isfinite(p) ? std::max(0.0, std::min(1.0, p)) : 0.0;
}

void SimulatedFlightCtrl::corrupt(std::string& out, std::size_t from) {
  if (!(corrupt_probability_ > 0.0)) return;  // no draws: the RNG sequence stays as before
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> mask(1, 255);
  for (std::size_t i = from; i < out.size(); ++i) {
    if (u01(rng_) < corrupt_probability_) {
      out[i] = static_cast<char>(static_cast<uint8_t>(out[i]) ^ static_cast<uint8_t>(mask(rng_)));
      ++stats_.corrupted_bytes_sent;
    }
  }
}

void SimulatedFlightCtrl::advanceModel(double t) {
  if (!started_) {
    started_ = true;
    model_t_ = t;
    wire_free_t_ = t;
    return;
  }
  const double dt = t - model_t_;
  if (!(dt > 0.0)) return;
  if (external_active_ && t - last_watchdog_t_ > params_.extern_timeout_s) external_active_ = false;
  const mk::ExternControl in = appliedInput();
  pitch_.step(dt, in.nick * params_.stick_gain);
  roll_.step(dt, in.roll * params_.stick_gain);
  yaw_rad_ = std::remainder(yaw_rad_ + in.yaw * params_.yaw_rate_radps_per_unit * dt, 2.0 * kPi);
  model_t_ = t;
}

void SimulatedFlightCtrl::setRcSwitch(bool on) { rc_switch_ = on; }

mk::ExternControl SimulatedFlightCtrl::appliedInput() const {
  if (!externalActive()) return rc_;
  if (!params_.external_adds_to_sticks) return last_extern_;
  mk::ExternControl m = rc_;
  auto sat8 = [](int v) { return static_cast<int8_t>(std::max(-128, std::min(127, v))); };
  m.nick = sat8(rc_.nick + last_extern_.nick);
  m.roll = sat8(rc_.roll + last_extern_.roll);
  m.yaw = sat8(rc_.yaw + last_extern_.yaw);
  m.gas = std::min(rc_.gas, last_extern_.gas);
  return m;
}

void SimulatedFlightCtrl::receive(const uint8_t* data, std::size_t n, double t) {
  advanceModel(t);
  if (t < hang_until_s_) {
    stats_.rx_discarded_bytes += n;
    return;
  }
  rx_t_ = t;
  decoder_.feed(data, n);
}

std::string SimulatedFlightCtrl::labelFor(int i) const {
  const mk::AnalogMap& m = params_.analog;
  const std::pair<const mk::AnalogChannel*, const char*> names[] = {{&m.angle_nick, "AngleNick"},
                                                                    {&m.angle_roll, "AngleRoll"},
                                                                    {&m.acc_nick, "AccNick"},
                                                                    {&m.acc_roll, "AccRoll"},
                                                                    {&m.gyro_yaw, "YawGyro"},
                                                                    {&m.altitude, "Height Value"},
                                                                    {&m.acc_z, "AccZ"},
                                                                    {&m.gas, "Gas"},
                                                                    {&m.compass, "Compass Value"},
                                                                    {&m.voltage, "Voltage [0.1V]"},
                                                                    {&m.gyro_nick, "GyroNick"},
                                                                    {&m.gyro_roll, "GyroRoll"}};
  for (const auto& n : names) {
    if (n.first->index == i) return n.second;
  }
  return "Analog" + std::to_string(i);
}

void SimulatedFlightCtrl::onFrame(const mk::Frame& f, double t) {
  if (params_.extern_timeout_any_frame) last_watchdog_t_ = t;
  switch (f.command) {
    case mk::cmd::kExternControl: {
      mk::ExternControl e;
      if (!mk::ExternControl::unpack(f.payload, e)) return;
      ++stats_.commands_received;
      last_extern_ = e;
      last_b_t_ = t;
      last_watchdog_t_ = t;
      external_active_ = e.valid();
      if (e.frame != 0) {
        replies_.emplace_back(t, mk::encodeFrame(params_.address, mk::cmd::kExternControlConfirm,
                                                 std::vector<uint8_t>{e.frame}));
      }
      if (on_command_) on_command_(e, t);
      break;
    }
    case mk::cmd::kDebugRequest: {
      if (f.payload.empty()) return;
      const double interval = f.payload[0] * 0.01;
      if (interval <= 0.0) {
        debug_interval_s_ = 0.0;
        return;
      }
      if (debug_interval_s_ <= 0.0) next_debug_t_ = t;
      debug_interval_s_ = interval;
      last_d_t_ = t;
      break;
    }
    case mk::cmd::kVersionRequest:
      replies_.emplace_back(
          t, mk::encodeFrame(params_.address, mk::cmd::kVersion, params_.version.pack()));
      break;
    case mk::cmd::kLabelRequest: {
      if (f.payload.empty()) return;
      mk::AnalogLabel l;
      l.index = f.payload[0];
      l.label = labelFor(l.index);
      replies_.emplace_back(t, mk::encodeFrame(params_.address, mk::cmd::kLabel, l.pack()));
      break;
    }
    default:
      break;
  }
}

std::string SimulatedFlightCtrl::debugFrame(double t) {
  if (sample_source_) {
    mk::DebugOut d = mk::debugFromSample(sample_source_(t), params_.analog);
    d.status[0] = externalActive() ? 0x01 : 0x00;
    return mk::encodeFrame(params_.address, mk::cmd::kDebug, d.pack());
  }
  mk::FlightCtrlSample s;
  const AttitudeOutput r = roll_.output();
  const AttitudeOutput p = pitch_.output();
  s.roll_rad = r.angle_rad;
  s.pitch_rad = p.angle_rad;
  s.roll_rate_radps = r.rate_radps;
  s.pitch_rate_radps = p.rate_radps;
  const mk::ExternControl in = appliedInput();
  s.yaw_rate_radps = in.yaw * params_.yaw_rate_radps_per_unit;
  // The compass reports heading in 0..360 deg.
  s.yaw_rad = yaw_rad_ < 0.0 ? yaw_rad_ + 2.0 * kPi : yaw_rad_;
  // Specific force in B (z down) of a vehicle hovering at this attitude: -g along W z.
  const double g = params_.gravity_mps2;
  s.acc_x_mps2 = g * std::sin(s.pitch_rad);
  s.acc_y_mps2 = -g * std::sin(s.roll_rad) * std::cos(s.pitch_rad);
  s.acc_z_mps2 = -g * std::cos(s.roll_rad) * std::cos(s.pitch_rad);
  s.altitude_m = params_.range_m;
  s.voltage_v = params_.voltage_v;
  s.gas = in.gas;
  mk::DebugOut d = mk::debugFromSample(s, params_.analog);
  d.status[0] = externalActive() ? 0x01 : 0x00;
  return mk::encodeFrame(params_.address, mk::cmd::kDebug, d.pack());
}

void SimulatedFlightCtrl::step(double t, std::string& out) {
  const std::size_t first_new = out.size();
  stepWire(t, out);
  corrupt(out, first_new);
}

void SimulatedFlightCtrl::stepWire(double t, std::string& out) {
  advanceModel(t);
  if (t < hang_until_s_) {
    // Nothing leaves a hung FC; afterwards the wire and the D schedule restart from now.
    wire_free_t_ = std::max(wire_free_t_, t);
    next_debug_t_ = std::max(next_debug_t_, t);
    return;
  }
  // Each item goes on the wire when both it is ready and the wire is free, and is handed to
  // out once its last byte has been sent: a frame arrives no earlier than the real wire allows.
  if (debug_interval_s_ > 0.0 && t - last_d_t_ > params_.debug_subscription_s) {
    debug_interval_s_ = 0.0;
  }
  const int baud = params_.baud;
  for (;;) {
    if (!replies_.empty()) {
      const double start = std::max(wire_free_t_, replies_.front().first);
      const double end = start + mk::wireTimeS(replies_.front().second.size(), baud);
      if (end > t) break;
      out += replies_.front().second;
      replies_.pop_front();
      wire_free_t_ = end;
      ++stats_.replies_sent;
      continue;
    }
    if (garbage_pending_ > 0) {
      const double start = std::max(wire_free_t_, garbage_ready_t_);
      const double end = start + mk::wireTimeS(garbage_pending_, baud);
      if (end > t) break;
      std::uniform_int_distribution<int> byte(0, 255);
      for (std::size_t i = 0; i < garbage_pending_; ++i) {
        char c;
        do {
          c = static_cast<char>(byte(rng_));
        } while (c == mk::kFrameStart || c == mk::kFrameEnd);
        out.push_back(c);
      }
      stats_.garbage_bytes_sent += garbage_pending_;
      garbage_pending_ = 0;
      wire_free_t_ = end;
      continue;
    }
    if (debug_interval_s_ > 0.0) {
      const double start = std::max(wire_free_t_, next_debug_t_);
      const std::size_t n = mk::frameBytes(mk::DebugOut::kSize);
      const double end = start + mk::wireTimeS(n, baud);
      if (end > t) break;
      std::string f = debugFrame(start);
      if (truncated_pending_ > 0) {
        f.resize(f.size() / 2);
        --truncated_pending_;
        ++stats_.truncated_frames_sent;
      } else if (bad_crc_pending_ > 0) {
        char& crc_lo = f[f.size() - 2];
        crc_lo = static_cast<char>(mk::kCharBase + ((crc_lo - mk::kCharBase + 1) % 64));
        --bad_crc_pending_;
        ++stats_.bad_crc_frames_sent;
      }
      out += f;
      ++stats_.debug_frames_sent;
      wire_free_t_ = start + mk::wireTimeS(f.size(), baud);
      next_debug_t_ = start + debug_interval_s_;
      continue;
    }
    break;
  }
}

}  // namespace sim
}  // namespace pole_quad
