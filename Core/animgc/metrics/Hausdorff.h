// Distances between point sets: the vertex Hausdorff distance of AHD
// (thesis eq. 5.2-5.4) and the diameter STED scales its temporal edges by.
#pragma once

#include <Eigen/Core>

namespace animgc
{

/// Largest distance from a point of `from` to its nearest point of `to`
/// (rows N x 3; eq. 5.3-5.4 on vertices), with a uniform grid over `to`.
double DirectedHausdorff(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to);

/// Largest distance between two rows of points (N x 3), exactly, pruned by
/// the triangle inequality around the bounding-box centre.
double PointSetDiameter(const Eigen::MatrixXd& points);

} // namespace animgc
