// From the stereo front end's output to the voting model's inputs: every left-image edge primitive
// becomes a VotingEdge (its 3D line element when it has a depth-reliable reconstruction, else 2D only),
// and the projection of the left camera frame C1 to the rectified left image.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "algorithms/perception/stereo_front_end.h"
#include "algorithms/surfaces/voting.h"

namespace tb::surfaces {

std::vector<VotingEdge> EdgesFromPerception(const StereoPerception& perception);
// P1 · [R1 | 0]: C1-frame points → rectified left pixels.
Eigen::Matrix<double, 3, 4> LeftCameraProjection(const StereoCalibration& calibration);
// The 2D positions of the left edge primitives (the mono extractor's "no edge nearby" test).
std::vector<cv::Point2d> EdgePositions(const StereoPerception& perception);

}  // namespace tb::surfaces
