#include "pole_quad/sim/closed_loop_sim.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <random>

#include "pole_quad/control/hover_thrust_model.h"
#include "pole_quad/control/servo_cycle.h"
#include "pole_quad/estimation/altitude_estimator.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/sim/lens_distortion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/quadrotor_plant.h"
#include "pole_quad/sim/sensor_models.h"
#include "pole_quad/vision/pole_tracking_cycle.h"

namespace pole_quad {
namespace sim {

namespace {

using estimation::HorizontalEkf;

// Frames in flight between exposure and the end of processing.
struct PendingFrame {
  double stamp_s = 0.0;                      // exposure
  double ready_s = 0.0;                      // processing done
  geometry::CameraPose pose;                 // kRendered: rendered when processed
  bool blank = false;                        // kRendered: a blacked-out frame
  std::array<geometry::ImageLine, 2> lines;  // kPerturbedLines
  bool lines_valid = false;
};

struct PendingCommand {
  double apply_s = 0.0;
  StickCommand stick;
  bool valid = false;
};

TableVector truthOf(const PlantState& s) {
  TableVector v;
  v << s.position_m.x(), s.position_m.y(), s.position_m.z(), s.velocity_mps.x(), s.velocity_mps.y(),
      s.velocity_mps.z(), s.roll_rad, s.pitch_rad;
  return v;
}

control::Setpoint setpointAt(const std::vector<TimedSetpoint>& list, double t) {
  control::Setpoint sp;
  for (const auto& s : list) {
    if (s.t_s <= t) sp = s.setpoint;
  }
  return sp;
}

}  // namespace

const std::array<const char*, 8>& tableStateNames() {
  static const std::array<const char*, 8> names = {"x_m",    "y_m",    "z_m",      "vx_mps",
                                                   "vy_mps", "vz_mps", "roll_rad", "pitch_rad"};
  return names;
}

estimation::HorizontalEkfParams ClosedLoopConfig::defaultEkfParams() {
  estimation::HorizontalEkfParams p;
  p.accel_noise_density = 0.06;  // IMU 0.3 m/s^2 per sample at 70 Hz is 0.036
  p.euler_rate_noise_density = 0.01;
  p.line_alpha_sigma_rad = 0.002;  // tracker: ~0.02 deg RMS, margin for blur and bias
  p.line_beta_sigma_px = 0.2;      // tracker: ~0.09 px RMS, -0.11 px edge bias
  p.imu_attitude_sigma_rad = 0.0087;
  p.euler_rates_from_fc_angles = false;  // SensorModels gives gyro rates, not angle differences
  p.yaw_sigma_rad = 0.001;
  p.gate_probability = 0.9999;
  return p;
}

RenderParams ClosedLoopConfig::fastRenderParams() {
  RenderParams p;
  p.fast_background = true;
  return p;
}

ClosedLoopResult runClosedLoop(const ClosedLoopConfig& c, std::uint32_t seed) {
  ClosedLoopResult res;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);

  QuadrotorPlant plant(c.plant, seed * 7919u + 1u);
  plant.reset(c.start_position_m, 0.0);
  SensorModels sensors(c.imu, c.sonar, c.plant.battery, c.plant.gravity_mps2, seed * 104729u + 3u);

  std::unique_ptr<PoleRenderer> renderer;
  std::unique_ptr<LensPostProcess> lens;
  std::unique_ptr<vision::PoleTrackingCycle> tracking;
  if (c.vision == VisionMode::kRendered) {
    geometry::CameraIntrinsics tracker_camera = c.camera;
    if (c.camera.distortion.any()) {
      lens.reset(new LensPostProcess(c.camera));
      if (c.tracker_ignores_distortion) tracker_camera.distortion = geometry::LensDistortion();
    }
    renderer.reset(
        new PoleRenderer(lens ? lens->renderCamera() : c.camera, c.pole, c.render, seed));
    // The onboard vision cycle (the filter's lines after a loss, as the tracker nodelet gets them
    // on estimation/horizontal). Its look-alike monitor reads beside the edges, beyond the
    // columns a band render draws: it runs on whole frames only (it reports, it decides
    // nothing the loop uses).
    vision::VisionParams vision = c.vision_params;
    if (c.render_search_band) vision.look_alike.window_px = 0;
    tracking.reset(new vision::PoleTrackingCycle(vision, vision::LinePredictorParams(),
                                                 tracker_camera, c.pole));
  }
  estimation::HorizontalEkfParams ekf_params = c.ekf;
  ekf_params.camera = c.camera;
  ekf_params.pole = c.pole;
  // The onboard estimation cycles, as the nodelets and the replay run them. Their horizon must
  // outlast the lines' modelled processing delay (67 ms at 30 Hz), as onboard it must outlast
  // the measured one, or every frame would arrive too late to be fused.
  estimation::HorizontalCycleParams cycle = c.cycle;
  cycle.horizon_s = std::max(cycle.horizon_s, c.processing_delay_s + 0.02);
  estimation::HorizontalEstimator horizontal(ekf_params, cycle);
  estimation::AltitudeEstimator altitude_cycle(c.altitude);
  const HorizontalEkf& ekf = horizontal.filter();
  const estimation::AltitudeKf& altitude = altitude_cycle.filter();
  // The controller's cycle as the nodelet runs it. Enabled once the first horizontal estimate
  // is out, as the operator does in flight: the first estimate is never a vision fix.
  control::ServoCycle servo(control::ServoCycleParams(), c.servo);
  servo.setInitialSetpoint(setpointAt(c.setpoints, 0.0));
  const double stick_per_rad = plant.stickPerRadian();

  const double dt = c.sim_step_s;
  const long steps = std::lround(c.duration_s / dt);
  const double frame_dt = 1.0 / c.camera_rate_hz, imu_dt = 1.0 / c.imu.rate_hz,
               sonar_dt = 1.0 / c.sonar.rate_hz;
  double next_frame = 0.0, next_imu = 0.0, next_sonar = 0.0;
  std::deque<PendingFrame> frames;
  std::deque<std::pair<double, estimation::ImuSample>> imu_queue;        // (delivery, sample)
  std::deque<std::pair<double, std::pair<double, double>>> sonar_queue;  // (delivery, (stamp, raw))
  std::deque<PendingCommand> commands;
  std::vector<TableVector> truth_history;  // truth at every sim step, index = step
  truth_history.reserve(steps + 1);
  truth_history.push_back(truthOf(plant.state()));

  double battery_v = c.plant.battery.full_v;
  StickCommand applied;
  applied.thrust = control::hoverThrust(c.servo.hover, plant.batteryVoltage(0.0));
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero();
  int accel_samples = 0;

  TableVector est_sq = TableVector::Zero();
  Eigen::Matrix<double, 6, 1> ctrl_sq = Eigen::Matrix<double, 6, 1>::Zero();
  long est_n = 0, ctrl_n = 0;
  auto truthAt = [&](double t) {
    const long i = std::max(0L, std::min<long>(truth_history.size() - 1, std::lround(t / dt)));
    return truth_history[i];
  };

  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    const PlantState& s = plant.state();

    // Sensors sample the plant at their own rates; the link delivers them later.
    if (t + 1e-9 >= next_imu) {
      // The accelerometer reports the mean acceleration since its last sample (its
      // anti-aliasing filter), not the instantaneous value of the white disturbance.
      PlantState averaged = s;
      if (accel_samples > 0) averaged.accel_mps2 = accel_sum / accel_samples;
      accel_sum.setZero();
      accel_samples = 0;
      imu_queue.push_back({t + c.imu.link_delay_s, sensors.imu(averaged)});
      battery_v = sensors.batteryVoltage(s);
      next_imu += imu_dt;
    }
    if (t + 1e-9 >= next_sonar) {
      sonar_queue.push_back({t + c.imu.link_delay_s, {t, sensors.sonarRaw(s)}});
      next_sonar += sonar_dt;
    }
    if (t + 1e-9 >= next_frame) {
      PendingFrame f;
      f.stamp_s = t;
      f.ready_s = t + c.processing_delay_s;
      const bool blank = t >= c.blackout_start_s && t < c.blackout_end_s;
      if (c.vision == VisionMode::kRendered) {
        f.pose = PoleRenderer::cameraPoseFromVehicle(s.position_m.x(), s.position_m.y(),
                                                     s.position_m.z(), s.roll_rad, s.pitch_rad,
                                                     s.yaw_rad);
        f.blank = blank;
      } else if (!blank) {
        geometry::PoleView view;
        if (geometry::projectPoleEdges(c.camera, c.pole, s.position_m.x(), s.position_m.y(),
                                       s.roll_rad, s.pitch_rad, s.yaw_rad, &view)) {
          for (int i = 0; i < 2; ++i) {
            f.lines[i].alpha = view.lines[i].alpha + c.perturbed_alpha_sigma_rad * n01(rng);
            f.lines[i].beta = view.lines[i].beta + c.perturbed_beta_sigma_px * n01(rng);
          }
          f.lines_valid = true;
        }
      }
      frames.push_back(f);
      next_frame += frame_dt;
    }

    // Deliveries of what the link has brought by now to the estimators, in stamp order; an
    // IMU sample before an echo of the same instant, as the bridge publishes a FlightCtrl frame.
    for (;;) {
      const bool imu_due = !imu_queue.empty() && imu_queue.front().first <= t + 1e-9;
      const bool sonar_due = !sonar_queue.empty() && sonar_queue.front().first <= t + 1e-9;
      if (!imu_due && !sonar_due) break;
      if (imu_due &&
          (!sonar_due || imu_queue.front().second.stamp_s <= sonar_queue.front().second.first)) {
        const estimation::ImuSample& imu = imu_queue.front().second;
        altitude_cycle.addImu(imu);
        horizontal.addImu(imu);
        imu_queue.pop_front();
      } else {
        const auto& so = sonar_queue.front().second;
        altitude_cycle.addSonar(so.first, so.second);
        sonar_queue.pop_front();
      }
    }

    // A processed frame: tracker, EKF, controller.
    while (!frames.empty() && frames.front().ready_s <= t + 1e-9) {
      PendingFrame f = frames.front();
      frames.pop_front();
      ++res.frames;
      vision::TrackStatus status = vision::TrackStatus::kLost;
      estimation::LineMeasurement z;
      z.stamp_s = f.stamp_s;
      bool have_lines = false;
      if (c.vision == VisionMode::kRendered) {
        // Rendered now rather than at exposure: in this mode only the renderer draws from rng
        // and frames are processed in exposure order, so the images are the same; but now the
        // tracker can say which columns it will read. A tracking frame is drawn only there
        // (about a fifth of the width in the hover: most of the simulator's time was the rest
        // of the frame), a bootstrap frame whole.
        RenderedFrame rf;
        cv::Mat image;
        if (lens) {
          renderThroughLens(*renderer, *lens, f.pose, rng, &rf);
          image = f.blank ? cv::Mat::zeros(rf.image.size(), CV_8UC1) : rf.image;
        } else {
          cv::Range cols = cv::Range::all();
          if (f.blank) {
            cols = cv::Range(0, 0);  // nothing drawn; the generator still advances
          } else if (c.render_search_band) {
            cols = tracking->tracker().nextSearchColumns();
          }
          const std::mt19937 rng_before = rng;
          renderer->render(f.pose, f.pose, rng, &rf, cols);
          image = f.blank ? cv::Mat::zeros(rf.image.size(), CV_8UC1) : rf.image;
          if (cols != cv::Range::all() && !f.blank) {
            ++res.frames_rendered_band;
            // A failed search recovers on the whole frame: drawn then, into the same buffer,
            // from the generator's state before the band (the band's pixels come out the same,
            // and rng ends where the band left it).
            tracking->tracker().setBeforeRecovery([&, rng_before]() {
              std::mt19937 again = rng_before;
              RenderedFrame whole;
              whole.image = image;
              renderer->render(f.pose, f.pose, again, &whole);
              ++res.frames_completed_for_recovery;
            });
          }
        }
        const vision::TrackResult tr = tracking->process(f.stamp_s, image).track;
        tracking->tracker().setBeforeRecovery(nullptr);
        status = tr.status;
        if (tr.valid()) {
          for (int i = 0; i < 2; ++i) {
            z.lines[i] = tr.lines[i].line;
            z.covariance[i] = tr.lines[i].covariance;
          }
          have_lines = true;
        }
      } else if (f.lines_valid) {
        z.lines = f.lines;
        have_lines = true;
        status = vision::TrackStatus::kTracking;
      }
      if (have_lines)
        ++res.frames_tracked;
      else
        ++res.frames_lost;

      const estimation::HorizontalEstimator::FrameResult frame = horizontal.addFrame(z, have_lines);

      // The estimates as the EKF and KF nodelets publish them: stamped with their own time,
      // the horizontal one only when the cycle published it, with its line-update count.
      if (altitude.initialized()) {
        control::AltitudeEstimate a;
        a.stamp_s = altitude.time();
        a.z_m = altitude.state()[0];
        a.vz_mps = altitude.state()[1];
        servo.onAltitude(a);
      }
      servo.onBattery(battery_v);
      servo.onEdges(f.stamp_s, have_lines, z.lines);  // the keep-out monitor, as pole/lines
      control::CycleTrigger trigger;
      if (frame.publish()) {
        control::HorizontalEstimate h;
        h.stamp_s = ekf.time();
        h.position_m = ekf.state().head<2>();
        h.velocity_mps = ekf.state().segment<2>(2);
        h.updates = ekf.lineCounters().count(estimation::Outcome::kAccepted);
        trigger = servo.onHorizontal(h, t);
        // What estimation/horizontal carries to the tracker.
        if (tracking)
          tracking->setEstimate(
              vision::PredictorEstimate::fromState(ekf.time(), ekf.state().data()));
      }
      servo.onSetpoint(setpointAt(c.setpoints, t));
      const control::CycleResult cycle = servo.cycle(trigger, t);
      const control::ServoCommand& cmd = cycle.command;
      if (trigger.run && !servo.enabled()) servo.enable(true);
      if (cmd.mode == control::ServoMode::kHandedBack) ++res.handed_back_cycles;
      if (cmd.mode == control::ServoMode::kHoldLevel) ++res.hold_level_cycles;
      PendingCommand pc;
      pc.apply_s = t + c.command_delay_s;
      pc.valid = cmd.valid;
      pc.stick.roll_stick = cmd.roll_rad * stick_per_rad;
      pc.stick.pitch_stick = cmd.pitch_rad * stick_per_rad;
      pc.stick.thrust = cmd.thrust;
      commands.push_back(pc);

      // Tables and trace: the estimate at its own stamp against the truth then.
      ClosedLoopSample smp;
      smp.t = t;
      smp.truth = truthAt(ekf.initialized() ? ekf.time() : t);
      smp.estimate << ekf.state()[0], ekf.state()[1], altitude.state()[0], ekf.state()[2],
          ekf.state()[3], altitude.state()[1], ekf.state()[4], ekf.state()[5];
      const auto& P = ekf.covariance();
      smp.sigma << std::sqrt(P(0, 0)), std::sqrt(P(1, 1)), std::sqrt(altitude.covariance()(0, 0)),
          std::sqrt(P(2, 2)), std::sqrt(P(3, 3)), std::sqrt(altitude.covariance()(1, 1)),
          std::sqrt(P(4, 4)), std::sqrt(P(5, 5));
      // The altitude filter runs on IMU stamps: compare it with the truth at its own time.
      const TableVector alt_truth = truthAt(altitude.time());
      smp.truth[2] = alt_truth[2];
      smp.truth[5] = alt_truth[5];
      const control::Setpoint sp = servo.controller().setpoint();
      smp.setpoint = Eigen::Vector3d(sp.x_m, sp.y_m, -sp.height_m);
      smp.velocity_setpoint = cmd.velocity_setpoint_mps;
      smp.mode = cmd.mode;
      smp.track = status;
      res.trace.push_back(smp);
      if (t >= c.metrics_start_s && t < c.metrics_end_s) {
        if (ekf.initialized() && altitude.initialized()) {
          const TableVector err = smp.estimate - smp.truth;
          est_sq += err.cwiseAbs2();
          for (int i = 0; i < 8; ++i) {
            if (std::abs(err[i]) <= 3.0 * smp.sigma[i]) res.within_3sigma[i] += 1.0;
          }
          ++est_n;
        }
        const TableVector now = truthAt(t);
        Eigen::Matrix<double, 6, 1> e;
        // Velocities against the position loop's output, the paper's "desired velocity"
        // (Fig. 12b); vertical velocity against zero (the altitude PID has no velocity
        // set-point).
        e << now[0] - sp.x_m, now[1] - sp.y_m, now[2] + sp.height_m,
            now[3] - cmd.velocity_setpoint_mps.x(), now[4] - cmd.velocity_setpoint_mps.y(), now[5];
        ctrl_sq += e.cwiseAbs2();
        ++ctrl_n;
      }
    }

    // Commands reach the FlightCtrl after the link delay; an invalid one hands back to the
    // RC pilot, simulated as a pilot holding level attitude and the hover throttle.
    while (!commands.empty() && commands.front().apply_s <= t + 1e-9) {
      const PendingCommand& pc = commands.front();
      if (pc.valid) {
        applied = pc.stick;
      } else {
        applied.roll_stick = applied.pitch_stick = 0.0;
        applied.thrust = control::hoverThrust(c.servo.hover, plant.state().battery_v);
      }
      commands.pop_front();
    }

    plant.step(dt, applied);
    accel_sum += plant.state().accel_mps2;
    ++accel_samples;
    truth_history.push_back(truthOf(plant.state()));
    res.min_distance_to_pole_m =
        std::min(res.min_distance_to_pole_m, plant.state().position_m.head<2>().norm());
  }

  if (est_n > 0) {
    res.estimation_rms = (est_sq / est_n).cwiseSqrt();
    res.within_3sigma /= static_cast<double>(est_n);
  }
  if (ctrl_n > 0) res.control_rms = (ctrl_sq / ctrl_n).cwiseSqrt();
  // Every start from the lines: the first, after lost vision or a gap, and after persistent
  // gating inside the filter's step.
  res.ekf_reinitialisations = horizontal.counters().initialisations + ekf.reinitializations();
  res.line_outcomes = ekf.lineCounters();
  res.sonar_outcomes = altitude.sonarCounters();
  res.simulated_s = steps * dt;
  return res;
}

double riseTime(const std::vector<ClosedLoopSample>& trace, double t_step, double x0, double x1) {
  const double lo = x0 + 0.1 * (x1 - x0), hi = x0 + 0.9 * (x1 - x0);
  const double sign = x1 > x0 ? 1.0 : -1.0;
  double t_lo = -1.0, t_hi = -1.0;
  for (const auto& s : trace) {
    if (s.t < t_step) continue;
    if (t_lo < 0 && sign * (s.truth[0] - lo) >= 0) t_lo = s.t;
    if (t_hi < 0 && sign * (s.truth[0] - hi) >= 0) {
      t_hi = s.t;
      break;
    }
  }
  return (t_lo >= 0 && t_hi >= 0) ? t_hi - t_lo : std::nan("");
}

double truthStd(const std::vector<ClosedLoopSample>& trace, int state, double t0, double t1) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& s : trace) {
    if (s.t < t0 || s.t >= t1) continue;
    sum += s.truth[state];
    sum2 += s.truth[state] * s.truth[state];
    ++n;
  }
  if (n < 2) return std::nan("");
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

}  // namespace sim
}  // namespace pole_quad
