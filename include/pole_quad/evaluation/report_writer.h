// The evaluator's outputs, one column per flight as in the paper's Tables I and II:
// Markdown (report.md), CSV (tables.csv: table, quantity, unit, one column per flight) and
// JSON (metrics.json via cv::FileStorage), and one Fig. 12-style PNG per flight (each state's
// estimate with its 3 sigma band against the truth, the set-points, the tracker status).
#pragma once

#include <string>
#include <vector>

#include "pole_quad/evaluation/flight_evaluation.h"

namespace pole_quad {
namespace evaluation {

// One row of the tables: a quantity with its unit and one value per flight (NaN = none).
struct ReportRow {
  std::string table;  // "table1", "within_3sigma", "table2", "consistency", "alignment", ...
  std::string quantity, unit;
  std::vector<double> values;
};

std::vector<ReportRow> reportRows(const std::vector<FlightEvaluation>& flights);

std::string markdownReport(const std::vector<FlightEvaluation>& flights);

// report.md, tables.csv, metrics.json and fig12_<k>_<name>.png in dir (which must exist).
// False with *error naming the file that could not be written.
bool writeReports(const std::vector<FlightEvaluation>& flights, const std::string& dir,
                  std::vector<std::string>* written, std::string* error);

// A file-name-safe version of a flight's name.
std::string safeName(const std::string& name);

}  // namespace evaluation
}  // namespace pole_quad
