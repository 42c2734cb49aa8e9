#include "pole_quad/evaluation/report_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/sim/time_series_plot.h"

namespace pole_quad {
namespace evaluation {

namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

std::string csvNum(double v) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof(b), "%.9g", v);
  return b;
}

std::string jsonKey(const std::string& s) {
  std::string k;
  for (char c : s) k += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (k.empty() || std::isdigit(static_cast<unsigned char>(k[0]))) k = "_" + k;
  return k;
}

}  // namespace

std::string safeName(const std::string& name) {
  std::string s;
  for (char c : name) {
    s +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  }
  return s.empty() ? "flight" : s;
}

std::vector<ReportRow> reportRows(const std::vector<FlightEvaluation>& f) {
  std::vector<ReportRow> rows;
  auto add = [&](const std::string& table, const std::string& q, const std::string& unit,
                 auto get) {
    ReportRow r{table, q, unit, {}};
    for (const FlightEvaluation& e : f) r.values.push_back(get(e));
    rows.push_back(r);
  };
  const char* names[8] = {"x", "y", "z", "vx", "vy", "vz", "roll", "pitch"};
  const char* units[8] = {"m", "m", "m", "m/s", "m/s", "m/s", "deg", "deg"};
  for (int i = 0; i < 8; ++i) {
    const double k = i >= 6 ? kDeg : 1.0;
    add("table1", names[i], units[i],
        [=](const FlightEvaluation& e) { return k * e.estimation.rms[i]; });
  }
  for (int i = 0; i < 8; ++i) {
    const double k = i >= 6 ? kDeg : 1.0;
    add("bias", names[i], units[i],
        [=](const FlightEvaluation& e) { return k * e.estimation.bias[i]; });
  }
  for (int i = 0; i < 8; ++i) {
    add("within_3sigma", names[i], "fraction",
        [=](const FlightEvaluation& e) { return e.estimation.within_3sigma[i]; });
  }
  for (int i = 0; i < 8; ++i) {
    add("nees_per_state", names[i], "(expect 1)",
        [=](const FlightEvaluation& e) { return e.estimation.nees[i]; });
  }
  for (int i = 0; i < 8; ++i) {
    const double k = i >= 6 ? kDeg : 1.0;
    add("truth_noise", names[i], units[i],
        [=](const FlightEvaluation& e) { return k * e.truth_sigma[i]; });
  }
  for (int i = 0; i < 6; ++i) {
    add("table2", names[i], units[i], [=](const FlightEvaluation& e) { return e.control.rms[i]; });
  }
  add("table2", "samples", "count",
      [](const FlightEvaluation& e) { return double(e.control.samples); });
  add("consistency", "horizontal_nees_mean", "(expect 6)",
      [](const FlightEvaluation& e) { return e.consistency.horizontal_nees_mean; });
  add("consistency", "horizontal_nees_within_band", "fraction",
      [](const FlightEvaluation& e) { return e.consistency.horizontal_within_band; });
  add("consistency", "altitude_nees_mean", "(expect 2)",
      [](const FlightEvaluation& e) { return e.consistency.altitude_nees_mean; });
  add("consistency", "altitude_nees_within_band", "fraction",
      [](const FlightEvaluation& e) { return e.consistency.altitude_within_band; });
  auto aligned = [](const FlightEvaluation& e) {
    return e.truth_source == "vicon" && e.alignment.ok;
  };
  auto nan = std::nan("");
  add("alignment", "time_offset", "ms", [=](const FlightEvaluation& e) {
    return aligned(e) ? 1000.0 * e.alignment.time_offset_s : nan;
  });
  add("alignment", "residual_rms", "m",
      [=](const FlightEvaluation& e) { return aligned(e) ? e.alignment.residual_rms_m : nan; });
  // The pole frame (REP-103, z up) in the Vicon world, as sil_simulator and
  // --vicon-to-pole state it: p_vicon = Rz(yaw) p_pole + c, with W = S pole.
  auto poleYaw = [](const FlightEvaluation& e) {
    // pole R vicon = Rz(yaw)^T = Rz(-yaw).
    const Eigen::Matrix3d pole_r_vicon = geometry::paperToRep() * e.alignment.rotation;
    return -geometry::eulerFromWorldFromBody(pole_r_vicon).z();
  };
  auto poleInVicon = [](const FlightEvaluation& e) -> Eigen::Vector3d {
    const Eigen::Matrix3d pole_r_vicon = geometry::paperToRep() * e.alignment.rotation;
    return -pole_r_vicon.transpose() * geometry::vectorToRep(e.alignment.translation_m);
  };
  add("alignment", "pole_yaw_in_vicon", "deg",
      [=](const FlightEvaluation& e) { return aligned(e) ? kDeg * poleYaw(e) : nan; });
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    add("alignment", std::string("pole_in_vicon_") + axes[i], "m",
        [=](const FlightEvaluation& e) { return aligned(e) ? poleInVicon(e)[i] : nan; });
  }
  // The marker's origin in the body frame (FLU), taking the marker's axes as the body's.
  for (int i = 0; i < 3; ++i) {
    add("alignment", std::string("marker_in_body_") + axes[i], "m", [=](const FlightEvaluation& e) {
      return aligned(e) ? -e.alignment.marker_offset_m[i] : nan;
    });
  }
  add("tracker", "frames", "count",
      [](const FlightEvaluation& e) { return double(e.tracker.frames); });
  add("tracker", "lost_fraction", "fraction", [=](const FlightEvaluation& e) {
    return e.tracker.frames > 0 ? double(e.tracker.lost) / e.tracker.frames : nan;
  });
  add("tracker", "longest_loss", "s",
      [](const FlightEvaluation& e) { return e.tracker.longest_loss_s; });
  add("interval", "start", "s", [](const FlightEvaluation& e) { return e.interval_start_s; });
  add("interval", "end", "s", [](const FlightEvaluation& e) { return e.interval_end_s; });
  return rows;
}

std::string markdownReport(const std::vector<FlightEvaluation>& f) {
  std::ostringstream o;
  const std::vector<ReportRow> rows = reportRows(f);
  auto header = [&](const std::string& title) {
    o << "\n## " << title << "\n\n| quantity | unit |";
    for (const auto& e : f) o << " " << e.name << " |";
    o << "\n|---|---|";
    for (std::size_t i = 0; i < f.size(); ++i) o << "---:|";
    o << "\n";
  };
  auto section = [&](const std::string& table, const std::string& title, int digits) {
    header(title);
    for (const ReportRow& r : rows) {
      if (r.table != table) continue;
      o << "| " << r.quantity << " | " << r.unit << " |";
      for (double v : r.values) o << " " << num(v, digits) << " |";
      o << "\n";
    }
  };
  o << "# Flight evaluation\n\n";
  o << "Truth:";
  for (const auto& e : f)
    o << " " << e.name << " = " << (e.truth_source.empty() ? "none" : e.truth_source)
      << (e.truth_source == "vicon" && e.alignment.ok ? " (" + e.alignment.rotation_method + ")"
                                                      : std::string())
      << ";";
  o << "\n\nThe consistency figures use the filter's covariance plus the truth's own noise "
       "(\"Truth noise\"; zero for the simulator's exact truth); the horizontal NEES is over "
       "x, y, vx, vy, roll, pitch.\n";
  section("table1", "Table I: estimation RMS error", 4);
  section("bias", "Mean estimation error (estimate - truth)", 4);
  section("within_3sigma", "Fraction of estimates inside 3 sigma", 3);
  section("consistency", "Filter consistency (NEES)", 3);
  section("nees_per_state", "Normalised squared error per state", 2);
  section("truth_noise", "Truth noise (1 sigma) in the consistency figures", 4);
  section("table2", "Table II: control RMS error (truth - set-point)", 4);
  o << "\nTable II: positions against control/setpoint; vx, vy against ";
  o << (f.empty() ? std::string("-") : f.front().control.velocity_reference);
  o << "; vz against zero; only cycles in mode servoing when control/mode was recorded; "
       "source of the flown state: ";
  for (const auto& e : f) o << e.name << " = " << e.control.source << "; ";
  o << "\n";
  section("alignment", "Alignment with Vicon", 4);
  section("tracker", "Tracker", 3);
  section("interval", "Interval (seconds from the first message)", 2);
  o << "\n## Problems\n\n";
  bool any = false;
  for (const auto& e : f) {
    for (const auto& p : e.problems) {
      o << "- " << e.name << ": " << p << "\n";
      any = true;
    }
  }
  if (!any) o << "none\n";
  return o.str();
}

namespace {

bool writePlot(const FlightEvaluation& e, const std::string& path) {
  std::vector<sim::PlotPanel> panels;
  const char* titles[8] = {"x [m]",    "y [m]",           "z [m] (down)", "vx [m/s]",
                           "vy [m/s]", "vz [m/s] (down)", "roll [deg]",   "pitch [deg]"};
  for (int i = 0; i < 8; ++i) {
    const bool alt = i == kZ || i == kVz;
    const std::vector<TraceSample>& tr = alt ? e.altitude_trace : e.horizontal_trace;
    const double k = i >= 6 ? kDeg : 1.0;
    sim::PlotPanel p;
    p.title = titles[i];
    p.x_label = "t [s]";
    sim::PlotBand band{"3 sigma", {}, {}, {}, cv::Scalar(235, 206, 135)};
    sim::PlotSeries est{"estimate", {}, {}, cv::Scalar(200, 0, 0), 1};
    sim::PlotSeries tru{
        e.truth_source.empty() ? "truth" : e.truth_source, {}, {}, cv::Scalar(0, 0, 0), 1};
    sim::PlotSeries sp{"set-point", {}, {}, cv::Scalar(0, 0, 220), 1};
    for (const TraceSample& s : tr) {
      if (std::isfinite(s.estimate[i])) {
        est.t.push_back(s.t);
        est.y.push_back(k * s.estimate[i]);
        if (std::isfinite(s.sigma[i])) {
          band.t.push_back(s.t);
          band.low.push_back(k * (s.estimate[i] - 3.0 * s.sigma[i]));
          band.high.push_back(k * (s.estimate[i] + 3.0 * s.sigma[i]));
        }
      }
      if (std::isfinite(s.truth[i])) {
        tru.t.push_back(s.t);
        tru.y.push_back(k * s.truth[i]);
      }
      if (i < 3 && std::isfinite(s.setpoint[i])) {
        sp.t.push_back(s.t);
        sp.y.push_back(s.setpoint[i]);
      }
    }
    if (!band.t.empty()) p.bands.push_back(band);
    if (!est.t.empty()) p.series.push_back(est);
    if (!tru.t.empty()) p.series.push_back(tru);
    if (!sp.t.empty()) p.series.push_back(sp);
    panels.push_back(p);
  }
  sim::PlotPanel tk;
  tk.title = "tracker status (0 lost, 1 bootstrapped, 2 tracking)";
  tk.x_label = "t [s]";
  sim::PlotSeries st{"status", {}, {}, cv::Scalar(0, 120, 0), 1};
  for (const TrackSample& s : e.tracks) {
    st.t.push_back(s.t);
    st.y.push_back(s.status);
  }
  if (!st.t.empty()) tk.series.push_back(st);
  panels.push_back(tk);
  return sim::writePlot(path, "Fig. 12 style: " + e.name, panels, 3);
}

}  // namespace

bool writeReports(const std::vector<FlightEvaluation>& f, const std::string& dir,
                  std::vector<std::string>* written, std::string* error) {
  const std::string md_path = dir + "/report.md";
  {
    std::ofstream md(md_path);
    md << markdownReport(f);
    if (!md) {
      *error = "cannot write " + md_path;
      return false;
    }
  }
  written->push_back(md_path);
  const std::vector<ReportRow> rows = reportRows(f);
  const std::string csv_path = dir + "/tables.csv";
  {
    std::ofstream csv(csv_path);
    csv << "table,quantity,unit";
    for (const auto& e : f) csv << "," << e.name;
    csv << "\n";
    for (const ReportRow& r : rows) {
      csv << r.table << "," << r.quantity << "," << r.unit;
      for (double v : r.values) csv << "," << csvNum(v);
      csv << "\n";
    }
    if (!csv) {
      *error = "cannot write " + csv_path;
      return false;
    }
  }
  written->push_back(csv_path);
  const std::string json_path = dir + "/metrics.json";
  try {
    cv::FileStorage fs(json_path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
    if (!fs.isOpened()) {
      *error = "cannot write " + json_path;
      return false;
    }
    fs << "flights"
       << "[";
    for (std::size_t k = 0; k < f.size(); ++k) {
      const FlightEvaluation& e = f[k];
      fs << "{";
      fs << "name" << e.name;
      fs << "truth_source" << (e.truth_source.empty() ? std::string("none") : e.truth_source);
      fs << "complete" << static_cast<int>(e.complete());
      std::string last_table;
      for (const ReportRow& r : rows) {
        if (r.table != last_table) {
          if (!last_table.empty()) fs << "}";
          fs << r.table << "{";
          last_table = r.table;
        }
        // A value that could not be evaluated is left out (JSON has no NaN).
        if (std::isfinite(r.values[k])) fs << jsonKey(r.quantity) << r.values[k];
      }
      if (!last_table.empty()) fs << "}";
      fs << "problems"
         << "[";
      for (const auto& p : e.problems) fs << p;
      fs << "]";
      fs << "}";
    }
    fs << "]";
    fs.release();
  } catch (const cv::Exception& ex) {
    *error = "cannot write " + json_path + ": " + ex.what();
    return false;
  }
  written->push_back(json_path);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const std::string png =
        dir + "/fig12_" + std::to_string(k) + "_" + safeName(f[k].name) + ".png";
    if (!writePlot(f[k], png)) {
      *error = "cannot write " + png;
      return false;
    }
    written->push_back(png);
  }
  return true;
}

}  // namespace evaluation
}  // namespace pole_quad
