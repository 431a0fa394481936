// Board geometry and reflectance (conventions in board_layout.h).
#include "board_layout.h"

#include <algorithm>
#include <cmath>

#include <opencv2/aruco/charuco.hpp>

#include "charuco_board.h"
#include "robocal/status.h"

namespace robocal::opencv_boards {

BoardLayout::BoardLayout(const BoardDefinition& definition) : def_(definition) {
  const double m = def_.margin;
  switch (def_.type) {
    case BoardType::kChessboard:
      for (int r = 0; r < def_.rows; ++r) {
        for (int c = 0; c < def_.cols; ++c) {
          points_.push_back({r * def_.cols + c, Eigen::Vector3d(c * def_.pitch_x, r * def_.pitch_y, 0.0), 0.0});
        }
      }
      extent_ << -def_.pitch_x - m, def_.cols * def_.pitch_x + m, -def_.pitch_y - m, def_.rows * def_.pitch_y + m;
      break;
    case BoardType::kCharuco: {
      const cv::Ptr<cv::aruco::CharucoBoard> board = MakeCharucoBoard(def_);
      for (size_t id = 0; id < board->chessboardCorners.size(); ++id) {
        const cv::Point3f& p = board->chessboardCorners[id];
        points_.push_back({static_cast<int>(id), Eigen::Vector3d(p.x, p.y, p.z), 0.0});
      }
      // Marker cells from the dictionary's bits, placed by OpenCV's own
      // marker corners (corner 0 = top left of the printed marker).
      const cv::Ptr<cv::aruco::Dictionary>& dictionary = board->dictionary;
      const int n = dictionary->markerSize;
      marker_cells_ = n + 2;
      square_cells_.assign(static_cast<size_t>(def_.cols) * def_.rows, {});
      for (size_t k = 0; k < board->ids.size(); ++k) {
        const std::vector<cv::Point3f>& corners = board->objPoints[k];
        const cv::Point3f centre = 0.25f * (corners[0] + corners[1] + corners[2] + corners[3]);
        const int i = static_cast<int>(std::floor(centre.x / def_.pitch_x));
        const int j = static_cast<int>(std::floor(centre.y / def_.pitch_y));
        ROBOCAL_CHECK(i >= 0 && i < def_.cols && j >= 0 && j < def_.rows && (i + j) % 2 == 1,
                      "ChArUco marker " << board->ids[k] << " outside a white square");
        const cv::Mat bits = cv::aruco::Dictionary::getBitsFromByteList(
            dictionary->bytesList.rowRange(board->ids[k], board->ids[k] + 1), n);
        std::vector<std::uint8_t> cells(static_cast<size_t>(marker_cells_) * marker_cells_, 0);
        for (int v = 0; v < n; ++v) {
          for (int u = 0; u < n; ++u) cells[(v + 1) * marker_cells_ + u + 1] = bits.at<std::uint8_t>(v, u) ? 1 : 0;
        }
        square_cells_[j * def_.cols + i] = std::move(cells);
      }
      extent_ << -m, def_.cols * def_.pitch_x + m, -m, def_.rows * def_.pitch_y + m;
      break;
    }
    case BoardType::kSymmetricCircles:
    case BoardType::kAsymmetricCircles: {
      const bool asymmetric = def_.type == BoardType::kAsymmetricCircles;
      for (int r = 0; r < def_.rows; ++r) {
        for (int c = 0; c < def_.cols; ++c) {
          const double x = (asymmetric ? 2 * c + r % 2 : c) * def_.pitch_x;
          points_.push_back({r * def_.cols + c, Eigen::Vector3d(x, r * def_.pitch_y, 0.0), 0.5 * def_.circle_diameter});
        }
      }
      const double width = (asymmetric ? 2 * def_.cols - 1 : def_.cols - 1) * def_.pitch_x;
      const double reach = 0.5 * def_.circle_diameter + m;
      extent_ << -reach, width + reach, -reach, (def_.rows - 1) * def_.pitch_y + reach;
      break;
    }
  }
}

Eigen::Vector2i BoardLayout::GridOf(int id) const {
  const int per_row = def_.type == BoardType::kCharuco ? def_.cols - 1 : def_.cols;
  return {id % per_row, id / per_row};
}

double BoardLayout::Reflectance(double x, double y) const {
  if (!(x >= extent_[0] && x < extent_[1] && y >= extent_[2] && y < extent_[3])) return -1.0;
  switch (def_.type) {
    case BoardType::kChessboard: return ChessboardReflectance(x, y);
    case BoardType::kCharuco: return CharucoReflectance(x, y);
    default: return CirclesReflectance(x, y);
  }
}

double BoardLayout::ChessboardReflectance(double x, double y) const {
  const int i = static_cast<int>(std::floor(x / def_.pitch_x)) + 1;
  const int j = static_cast<int>(std::floor(y / def_.pitch_y)) + 1;
  if (i < 0 || i > def_.cols || j < 0 || j > def_.rows) return 1.0;  // margin
  return (i + j) % 2 == 0 ? 0.0 : 1.0;
}

double BoardLayout::CharucoReflectance(double x, double y) const {
  const int i = static_cast<int>(std::floor(x / def_.pitch_x));
  const int j = static_cast<int>(std::floor(y / def_.pitch_y));
  if (i < 0 || i >= def_.cols || j < 0 || j >= def_.rows) return 1.0;  // margin
  if ((i + j) % 2 == 0) return 0.0;
  const std::vector<std::uint8_t>& cells = square_cells_[j * def_.cols + i];
  // The marker is centred in its square.
  const double inset = 0.5 * (def_.pitch_x - def_.marker_size);
  const double u = (x - i * def_.pitch_x - inset) / def_.marker_size;
  const double v = (y - j * def_.pitch_y - inset) / def_.marker_size;
  if (cells.empty() || u < 0.0 || u >= 1.0 || v < 0.0 || v >= 1.0) return 1.0;
  const int cu = std::min(marker_cells_ - 1, static_cast<int>(u * marker_cells_));
  const int cv = std::min(marker_cells_ - 1, static_cast<int>(v * marker_cells_));
  return cells[cv * marker_cells_ + cu] ? 1.0 : 0.0;
}

double BoardLayout::CirclesReflectance(double x, double y) const {
  const bool light = def_.polarity == Polarity::kLight;
  const double circle = light ? 1.0 : 0.0, plate = light ? 0.0 : 1.0;
  const double r = 0.5 * def_.circle_diameter;
  const int row = static_cast<int>(std::lround(y / def_.pitch_y));
  for (int b = row - 1; b <= row + 1; ++b) {
    if (b < 0 || b >= def_.rows) continue;
    const bool asymmetric = def_.type == BoardType::kAsymmetricCircles;
    const double shift = asymmetric ? (b % 2) * def_.pitch_x : 0.0;
    const double step = asymmetric ? 2.0 * def_.pitch_x : def_.pitch_x;
    const int c = static_cast<int>(std::lround((x - shift) / step));
    if (c < 0 || c >= def_.cols) continue;
    const double dx = x - (shift + c * step), dy = y - b * def_.pitch_y;
    if (dx * dx + dy * dy < r * r) return circle;
  }
  return plate;
}

}  // namespace robocal::opencv_boards
