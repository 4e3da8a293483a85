#include "rescue_mapping/map_images.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace rescue_mapping {

namespace {
cv::Mat colourise(const cv::Mat& value01, const cv::Mat& known, int colormap) {
  cv::Mat grey;
  value01.convertTo(grey, CV_8U, 255.0);
  cv::Mat colour;
  cv::applyColorMap(grey, colour, colormap);
  colour.setTo(cv::Scalar(0, 0, 0), ~known);
  return colour;
}
}  // namespace

cv::Mat heightImage(const ElevationMap& map, bool smoothed, double h_min, double h_max) {
  const int n = map.cells();
  cv::Mat v(n, n, CV_32F, cv::Scalar(0)), known(n, n, CV_8U, cv::Scalar(0));
  const double span = std::max(1e-6, h_max - h_min);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const ElevationCell& c = map.cell(i, j);
      const float h = smoothed ? c.smoothed : c.height;
      if (std::isnan(h)) continue;
      v.at<float>(n - 1 - j, i) = static_cast<float>(std::clamp((h - h_min) / span, 0.0, 1.0));
      known.at<uint8_t>(n - 1 - j, i) = 255;
    }
  return colourise(v, known, cv::COLORMAP_JET);
}

cv::Mat sigmaImage(const ElevationMap& map, double sigma_max) {
  const int n = map.cells();
  cv::Mat v(n, n, CV_32F, cv::Scalar(0)), known(n, n, CV_8U, cv::Scalar(0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double var = map.inflatedVariance(i, j);
      if (std::isnan(var)) continue;
      v.at<float>(n - 1 - j, i) = static_cast<float>(std::clamp(std::sqrt(std::max(var, 0.0)) / sigma_max, 0.0, 1.0));
      known.at<uint8_t>(n - 1 - j, i) = 255;
    }
  return colourise(v, known, cv::COLORMAP_HOT);
}

cv::Mat occupancyImage(const OccupancyGrid& grid) {
  cv::Mat img(grid.height(), grid.width(), CV_8U, cv::Scalar(128));
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i)
      if (grid.explored(i, j))
        img.at<uint8_t>(grid.height() - 1 - j, i) =
            static_cast<uint8_t>(std::lround(255.0 * (1.0 - grid.probability(i, j))));
  return img;
}

bool writePng(const std::string& path, const cv::Mat& image, std::string* error) {
  try {
    if (cv::imwrite(path, image)) return true;
  } catch (const cv::Exception& e) {
    if (error) *error = e.what();
    return false;
  }
  if (error) *error = "cannot write " + path;
  return false;
}

}  // namespace rescue_mapping
