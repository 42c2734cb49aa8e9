// Figures for the simulators' reports, drawn with OpenCV so that the offline tools need
// neither Python nor a display: a grid of panels, each with time series and an optional
// shaded band (the filters' +-3 sigma), in the style of the paper's Figs. 6, 10 and 12.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pole_quad {
namespace sim {

struct PlotSeries {
  std::string label;
  std::vector<double> t, y;
  cv::Scalar color = cv::Scalar(0, 0, 0);  // BGR
  int thickness = 1;
};

struct PlotBand {
  std::string label;
  std::vector<double> t, low, high;
  cv::Scalar color = cv::Scalar(235, 206, 135);  // BGR light blue
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
};

// Renders panels in a grid of `columns`, each panel_width x panel_height pixels, with a
// figure title on top. Returns a CV_8UC3 image.
cv::Mat renderPlot(const std::string& title, const std::vector<PlotPanel>& panels, int columns,
                   int panel_width = 560, int panel_height = 300);

// renderPlot + cv::imwrite; false (with no exception) when the file cannot be written.
bool writePlot(const std::string& path, const std::string& title,
               const std::vector<PlotPanel>& panels, int columns);

}  // namespace sim
}  // namespace pole_quad
