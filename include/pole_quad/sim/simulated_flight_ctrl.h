// A stand-in MikroKopter FlightCtrl without ROS or clocks: consumes the bytes the onboard
// computer sends and produces the bytes the FlightCtrl would put on the wire by a given
// simulated time. Streams 'D' at the requested interval but never faster than the baud rate
// allows (so the IMU rate is set by the link budget, Sec. VI-A), answers 'v' and 'a', applies
// ExternControl to the eq. 23 attitude model with the stock firmware's semantics (added to the
// RC sticks, gas at most the stick throttle, only while the RC switch allows it; see
// simulated_flight_ctrl_params.h), falls back to the RC input on Config = 0 or 5.1 s without
// any frame, and injects faults on request (garbage, bad CRCs, truncated frames, a hang,
// corrupted bytes). A sample source (the software-in-the-loop world) may supply what the D
// frames report; without one the FC's own eq. 23 model of a hovering vehicle does.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <string>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/stream_decoder.h"
#include "pole_quad/sim/attitude_model.h"
#include "pole_quad/sim/simulated_flight_ctrl_params.h"

namespace pole_quad {
namespace sim {

struct SimulatedFlightCtrlStats {
  uint64_t debug_frames_sent = 0;  // every D frame put on the wire, faulty ones included
  uint64_t replies_sent = 0;       // V, A, B
  uint64_t commands_received = 0;  // valid 'b' frames
  uint64_t garbage_bytes_sent = 0;
  uint64_t bad_crc_frames_sent = 0;
  uint64_t truncated_frames_sent = 0;
  uint64_t rx_discarded_bytes = 0;    // input dropped while hung
  uint64_t corrupted_bytes_sent = 0;  // bytes altered by the byte-corruption fault
};

class SimulatedFlightCtrl {
 public:
  using CommandHandler = std::function<void(const mikrokopter::ExternControl&, double t_s)>;
  // Called when a D frame starts on the wire (t_s its start): what the frame reports. The
  // status byte (external control active) stays the FC's own.
  using SampleSource = std::function<mikrokopter::FlightCtrlSample(double t_s)>;

  explicit SimulatedFlightCtrl(const SimulatedFlightCtrlParams& params = {});
  // The decoder's handler refers to this object: not copyable or movable.
  SimulatedFlightCtrl(const SimulatedFlightCtrl&) = delete;
  SimulatedFlightCtrl& operator=(const SimulatedFlightCtrl&) = delete;

  // Bytes from the onboard computer, received at t_s.
  void receive(const uint8_t* data, std::size_t n, double t_s);
  void receive(const std::string& s, double t_s) {
    receive(reinterpret_cast<const uint8_t*>(s.data()), s.size(), t_s);
  }
  // Advances the model to t_s (non-decreasing) and appends to out the bytes the FC has
  // finished putting on the wire by then.
  void step(double t_s, std::string& out);

  // The RC pilot's sticks (nick, roll, yaw, gas in ExternControl units): alone whenever
  // external control is not active, else mixed with the computer's (params).
  void setRcInput(const mikrokopter::ExternControl& rc) { rc_ = rc; }
  // The RC channel the firmware reads as Parameter_ExternalControl: external control is applied
  // only while it is on (> 128). Turning it off is the pilot's takeover; turning it on again
  // applies the last ExternControl at once if its Config still says so. Default on.
  void setRcSwitch(bool on);
  bool rcSwitch() const { return rc_switch_; }
  // What the attitude model is driven with now (RC alone, or RC and external mixed).
  mikrokopter::ExternControl appliedInput() const;
  void setCommandHandler(CommandHandler h) { on_command_ = std::move(h); }
  // With a source set, D frames report its samples instead of the FC's own attitude model.
  void setSampleSource(SampleSource s) { sample_source_ = std::move(s); }
  // A new wire (e.g. the pseudo-terminal was reopened): forgets half-received input and the
  // debug subscription (the onboard computer has to ask again).
  void resetLink();

  // Faults, applied to the next frames on the wire.
  void injectGarbage(std::size_t n_bytes);  // random bytes, never '#' or '\r'
  void injectBadCrc(int n_frames);          // next n D frames with a wrong CRC
  void injectTruncated(int n_frames);       // next n D frames cut in half (no '\r')
  void hang(double until_s);                // silent and deaf until then
  // Every byte put on the wire from now on is altered (XOR with a random non-zero value) with
  // this probability; 0 = off (the default). Values outside [0, 1] are clamped.
  void setByteCorruption(double probability);
  double byteCorruption() const { return corrupt_probability_; }

  // ExternControl is applied: its Config says so, the watchdog has not expired, the RC switch
  // is on.
  bool externalActive() const { return external_active_ && rc_switch_; }
  // Seconds since the last frame that reset the watchdog (any frame, or 'b' only).
  double watchdogAgeS(double t_s) const { return t_s - last_watchdog_t_; }
  bool streaming() const { return debug_interval_s_ > 0.0; }
  double debugIntervalS() const { return debug_interval_s_; }
  const mikrokopter::ExternControl& lastExternControl() const { return last_extern_; }
  double rollRad() const { return roll_.output().angle_rad; }
  double pitchRad() const { return pitch_.output().angle_rad; }
  double yawRad() const { return yaw_rad_; }
  const SimulatedFlightCtrlStats& stats() const { return stats_; }
  const mikrokopter::StreamDecoderStats& rxStats() const { return decoder_.stats(); }
  const SimulatedFlightCtrlParams& params() const { return params_; }

 private:
  void onFrame(const mikrokopter::Frame& f, double t_s);
  void advanceModel(double t_s);
  std::string debugFrame(double t_s);
  void corrupt(std::string& out, std::size_t from);
  void stepWire(double t_s, std::string& out);
  std::string labelFor(int index) const;

  SimulatedFlightCtrlParams params_;
  mikrokopter::StreamDecoder decoder_;
  AttitudeModel roll_, pitch_;
  double yaw_rad_ = 0.0;
  double model_t_ = 0.0;
  bool started_ = false;
  double rx_t_ = 0.0;  // time of the bytes being decoded
  mikrokopter::ExternControl rc_;
  mikrokopter::ExternControl last_extern_;
  bool external_active_ = false;
  double last_b_t_ = -1e9;
  double last_watchdog_t_ = -1e9;
  bool rc_switch_ = true;
  double debug_interval_s_ = 0.0;
  double last_d_t_ = -1e9;
  double next_debug_t_ = 0.0;
  double wire_free_t_ = 0.0;
  double hang_until_s_ = -1e9;
  std::deque<std::pair<double, std::string>> replies_;  // (ready time, frame)
  std::size_t garbage_pending_ = 0;
  double garbage_ready_t_ = 0.0;
  int bad_crc_pending_ = 0;
  int truncated_pending_ = 0;
  std::mt19937_64 rng_;
  CommandHandler on_command_;
  SampleSource sample_source_;
  double corrupt_probability_ = 0.0;
  SimulatedFlightCtrlStats stats_;
};

}  // namespace sim
}  // namespace pole_quad
