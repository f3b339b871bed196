// Private to core/io: Image to and from OpenCV's 8-bit BGR matrices.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gripsim/io/raster.hpp"

namespace gripsim::io {

inline cv::Mat bgrMatOf(const Image& im) {
  const cv::Mat rgb(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

inline Image imageOfBgrMat(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Image im;
  im.width = rgb.cols;
  im.height = rgb.rows;
  im.rgb.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return im;
}

}  // namespace gripsim::io
