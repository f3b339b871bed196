// Private: the grasping contour of a binary mask, shared by the image and mesh adapters.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gripsim/contour.hpp"
#include "gripsim/io/shape_source.hpp"

namespace gripsim::io::detail {

// The outer boundary of one object of a mask, in image coordinates (x right, y down, pixels).
struct Outline {
  std::vector<cv::Point> chain;       // every boundary pixel centre, in order
  std::vector<cv::Point> simplified;  // the same with collinear runs dropped
  double extent_px = 0;               // longest bounding-box side of the chain
};

// Outer contour of the largest object (non-zero pixels) of mask. Adds notes on other
// objects, holes and cleaning. Throws InputError(source, ...) when there is no object or its
// outline cannot be made simple.
Outline largestOutline(const cv::Mat& mask, const std::string& source, LoadNotes* notes);

// The world contour of an outline: px_to_mm maps image points to mm (y up). Uses the
// simplified polygon, or the full chain should simplification have made it touch itself.
Contour contourFromOutline(const Outline& outline,
                           const std::function<Vec2(const cv::Point&)>& px_to_mm,
                           const std::string& source);

// What is wrong with an object extent_mm across, empty when a scene can hold it (1 to 5000
// mm): anything else is a wrong scale or unit. checkObjectSize throws it as InputError(source, ...).
std::string objectSizeProblem(double extent_mm);
void checkObjectSize(double extent_mm, const std::string& source);

}  // namespace gripsim::io::detail
