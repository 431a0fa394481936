// The halcon_circles target plugin (docs/targets.md): circle-mark plates,
// hexagonal with finder patterns or a rectangular grid with an origin dot.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "circle_target.h"
#include "identification.h"
#include "mark_extraction.h"
#include "robocal/plugin_abi.h"

namespace robocal::circles {

namespace {

class HalconCirclesTarget : public PointTarget {
 public:
  explicit HalconCirclesTarget(CircleTargetDefinition definition) : plate_(std::move(definition)) {}

  std::string Name() const override { return "halcon_circles"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return plate_.control_points(); }
  Eigen::Vector4d PlateExtent() const override { return plate_.definition().plate_extent; }
  double Reflectance(double x, double y) const override { return plate_.Reflectance(x, y); }
  int PrintedSide() const override { return plate_.definition().front_is_positive_z ? +1 : -1; }

  Detection Detect(const GrayImage& image) const override {
    Detection detection;
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
      detection.message = "empty or malformed image";
      return detection;
    }
    const cv::Mat gray(image.height, image.width, CV_8UC1,
                       const_cast<std::uint8_t*>(image.pixels.data()));
    std::vector<BorderRegion> border_regions;
    const std::vector<ImageMark> marks = ExtractMarks(gray, MarkExtractionOptions(), &border_regions);
    const Identification id = plate_.definition().layout == CircleLayout::kHexagonal
                                  ? IdentifyHexagonal(plate_, marks)
                                  : IdentifyRectGrid(plate_, marks, border_regions, image.width, image.height);
    detection.message = id.message;
    if (!id.ok) return detection;
    detection.found = true;
    std::vector<std::pair<int, int>> by_id = id.marks;
    std::sort(by_id.begin(), by_id.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
    for (const auto& [mark, cp_id] : by_id) {
      const Ellipse& e = marks[mark].ellipse;
      detection.points.push_back(ImagePoint{cp_id, e.centre});
      const int n = std::clamp(static_cast<int>(2.0 * M_PI * e.a / 3.0), 16, 96);
      detection.outlines.push_back(e.Sample(n));
      detection.outline_ids.push_back(cp_id);
    }
    return detection;
  }

 private:
  CirclePlate plate_;
};

TargetModel* Create(const std::string& config_json, const std::string& base_dir, std::string* error) {
  (void)base_dir;
  StatusOr<CircleTargetDefinition> definition = ParseCircleTarget(config_json, "target");
  if (!definition.ok()) {
    *error = definition.message();
    return nullptr;
  }
  return new HalconCirclesTarget(std::move(definition).value());
}

}  // namespace

}  // namespace robocal::circles

ROBOCAL_DEFINE_TARGET_PLUGIN("halcon_circles", "1.0.0",
                             "circle-mark plates: HALCON-style hexagonal with finder patterns, "
                             "rectangular grid with an origin dot",
                             &robocal::circles::Create)
