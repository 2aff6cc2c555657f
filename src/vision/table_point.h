#pragma once
/// @file
/// An object on the table: its colour name and its centre.

#include <string>

#include <Eigen/Core>

namespace mearm::vision {

struct TablePoint {
  std::string color;
  Eigen::Vector2d xy_cm = Eigen::Vector2d::Zero();  ///< (x, y) in the base frame B
};

}  // namespace mearm::vision
