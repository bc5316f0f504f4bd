// A printed chessboard seen by a camera with known intrinsics and distortion: the simulator's
// calibration target (the console's calibration panel on the simulator, and the tests).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "loc/calibration.h"

namespace waymark::sim {

/// Renders the board (cols × rows inner corners, squares of board.square_m) posed by rvec/tvec in
/// the camera frame: squares drawn as anti-aliased polygons with subdivided edges so lens
/// distortion bends them, dark 20 on a light 235 page.
cv::Mat renderChessboardView(const loc::ChessboardSpec& board, const cv::Matx33d& K,
                             const std::vector<double>& dist, const cv::Vec3d& rvec,
                             const cv::Vec3d& tvec, cv::Size size);

/// The k-th view of a board an operator moves as the coverage bars ask: over the whole field of
/// view (centre, corners, edges), near and far (the board filling 25–65 % of the image width) and
/// tilted up to 40° about both axes. The first 15 views cover every bar; later ones revisit the
/// schedule with small shifts. The pose (board frame: corner 0 at the origin, z into the board)
/// is chosen so the board's centre lands where the schedule says in an image of `size` seen
/// through K.
void chessboardSweep(int k, const loc::ChessboardSpec& board, const cv::Matx33d& K, cv::Size size,
                     cv::Vec3d& rvec, cv::Vec3d& tvec);

/// The k-th of a set of varied board poses (tilted about both axes, shifted, at 0.5–0.8 m) that
/// together constrain every intrinsic; k cycles through 9 poses.
void chessboardPose(int k, cv::Vec3d& rvec, cv::Vec3d& tvec);

}  // namespace waymark::sim
