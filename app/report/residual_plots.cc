#include "residual_plots.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkActor2D.h>
#include <vtkAxis.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkCoordinate.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotBar.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "residual_statistics.h"
#include "vtk_output.h"

namespace robocal::report {
namespace {

constexpr int kChartWidth = 1280;
constexpr int kChartHeight = 720;
constexpr int kVectorWidth = 1280;
constexpr int kVectorHeight = 1024;
constexpr double kMargin = 60.0;  // px of the output image around the sensor outline
constexpr int kFieldColumns = 16;  // cells across the image for the mean residual field

std::string Format(double value, int digits) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(digits);
  text << value;
  return text.str();
}

}  // namespace

Status RenderRmsPerImage(const ReportInput& input, const std::string& png_path,
                         nlohmann::json* summary) {
  const std::vector<ImageRms> images = PerImageRms(input.residuals);
  if (images.empty()) return Status::Error(png_path + ": no residuals to plot");

  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> image_index;
  image_index->SetName("image");
  vtkNew<vtkDoubleArray> rms;
  rms->SetName("RMS residual [px]");
  table->AddColumn(image_index);
  table->AddColumn(rms);
  table->SetNumberOfRows(static_cast<vtkIdType>(images.size()));
  for (size_t k = 0; k < images.size(); ++k) {
    table->SetValue(static_cast<vtkIdType>(k), 0, images[k].capture);
    table->SetValue(static_cast<vtkIdType>(k), 1, images[k].rms_px);
  }

  vtkNew<vtkContextView> view;
  UseFigureWindow(view, kChartWidth, kChartHeight);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  vtkPlot* bars = chart->AddPlot(vtkChart::BAR);
  bars->SetInputData(table, 0, 1);
  bars->SetColor(31, 119, 180, 255);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("image (capture index)");
  if (images.size() <= 40) {  // one labelled tick per image
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    for (const ImageRms& image : images) {
      ticks->InsertNextValue(image.capture);
      labels->InsertNextValue(std::to_string(image.capture));
    }
    chart->GetAxis(vtkAxis::BOTTOM)->SetCustomTickPositions(ticks, labels);
  }
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMS residual [px]");
  std::string title = "RMS residual per image";
  if (input.rms_px) title += ", overall " + Format(*input.rms_px, 3) + " px";
  if (input.sigma0) title += ", sigma0 = " + Format(*input.sigma0, 3);
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(18);
  chart->SetShowLegend(false);

  ROBOCAL_RETURN_IF_ERROR(WriteWindowPng(view->GetRenderWindow(), png_path));
  nlohmann::json per_image = nlohmann::json::array();
  for (const ImageRms& image : images) {
    per_image.push_back({{"capture", image.capture},
                         {"station", image.station},
                         {"points", image.points},
                         {"rms_px", image.rms_px}});
  }
  (*summary)["per_image"] = per_image;
  return Status::Ok();
}

namespace {

// An arrow from `p_px` along `v_px` (image pixels, x right, y down).
struct Arrow {
  Eigen::Vector2d p_px;
  Eigen::Vector2d v_px;
};

// Draws the sensor outline (width x height px) and every arrow, magnified by
// `magnification`, with a dot at its start, and writes the PNG.
Status DrawArrowImage(const std::vector<Arrow>& arrows, double width, double height,
                      double magnification, const std::string& title, double line_width,
                      const std::string& png_path) {
  const double scale_to_screen =
      std::min((kVectorWidth - 2 * kMargin) / width, (kVectorHeight - 2 * kMargin) / height);
  // Image pixel (x right, y down) -> screen (x right, y up).
  auto to_screen = [&](const Eigen::Vector2d& p_px) {
    return Eigen::Vector2d(kMargin + scale_to_screen * p_px.x(),
                           kVectorHeight - kMargin - scale_to_screen * p_px.y());
  };

  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  auto add_line = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, unsigned char r,
                      unsigned char g, unsigned char bl) {
    const vtkIdType ids[2] = {points->InsertNextPoint(a.x(), a.y(), 0.0),
                              points->InsertNextPoint(b.x(), b.y(), 0.0)};
    lines->InsertNextCell(2, ids);
    const unsigned char rgb[3] = {r, g, bl};
    colours->InsertNextTypedTuple(rgb);
  };
  const Eigen::Vector2d corners[4] = {
      {-0.5, -0.5}, {width - 0.5, -0.5}, {width - 0.5, height - 0.5}, {-0.5, height - 0.5}};
  for (int k = 0; k < 4; ++k) {
    add_line(to_screen(corners[k]), to_screen(corners[(k + 1) % 4]), 60, 60, 60);
  }
  for (const Arrow& arrow : arrows) {
    add_line(to_screen(arrow.p_px), to_screen(arrow.p_px + magnification * arrow.v_px), 214, 39,
             40);
  }
  vtkNew<vtkPolyData> line_data;
  line_data->SetPoints(points);
  line_data->SetLines(lines);
  line_data->GetCellData()->SetScalars(colours);

  vtkNew<vtkPoints> dot_points;
  vtkNew<vtkCellArray> vertices;
  for (const Arrow& arrow : arrows) {
    const Eigen::Vector2d screen = to_screen(arrow.p_px);
    const vtkIdType id = dot_points->InsertNextPoint(screen.x(), screen.y(), 0.0);
    vertices->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> dot_data;
  dot_data->SetPoints(dot_points);
  dot_data->SetVerts(vertices);

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkCoordinate> display_coordinates;
  display_coordinates->SetCoordinateSystemToDisplay();
  for (vtkPolyData* data : {line_data.GetPointer(), dot_data.GetPointer()}) {
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(data);
    mapper->SetTransformCoordinate(display_coordinates);
    vtkNew<vtkActor2D> actor;
    actor->SetMapper(mapper);
    if (data == dot_data.GetPointer()) {
      mapper->ScalarVisibilityOff();
      actor->GetProperty()->SetColor(0.1, 0.1, 0.1);
      actor->GetProperty()->SetPointSize(3.0f);
    } else {
      actor->GetProperty()->SetLineWidth(static_cast<float>(line_width));
    }
    renderer->AddActor2D(actor);
  }
  vtkNew<vtkTextActor> caption;
  caption->SetInput(title.c_str());
  caption->SetDisplayPosition(12, kVectorHeight - 34);
  caption->GetTextProperty()->SetFontSize(18);
  caption->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  renderer->AddActor2D(caption);

  const vtkSmartPointer<vtkRenderWindow> window = FigureWindow(kVectorWidth, kVectorHeight);
  window->AddRenderer(renderer);
  return WriteWindowPng(window, png_path);
}

// The residuals with a known observed position, and the sensor outline: the
// image size, else the bounding box of the points.
std::vector<Arrow> PlacedResiduals(const ReportInput& input, double* width, double* height) {
  std::vector<Arrow> arrows;
  for (const ResidualRow& row : input.residuals) {
    if (row.p_px) arrows.push_back({*row.p_px, row.v_px});
  }
  *width = input.camera.width_px;
  *height = input.camera.height_px;
  if (*width <= 0 || *height <= 0) {
    *width = 1.0;
    *height = 1.0;
    for (const Arrow& arrow : arrows) {
      *width = std::max(*width, arrow.p_px.x() + 1.0);
      *height = std::max(*height, arrow.p_px.y() + 1.0);
    }
  }
  return arrows;
}

// The placed residuals and the plotted sensor area.
struct PlottedResiduals {
  std::vector<Arrow> arrows;
  double width = 0.0;  // [px]
  double height = 0.0;
};

// PlacedResiduals, or the error "<png_path>: no residual with a known
// observed position to plot" when there is none.

StatusOr<PlottedResiduals> PlacedResidualsToPlot(const ReportInput& input,
                                                 const std::string& png_path) {
  PlottedResiduals plotted;
  plotted.arrows = PlacedResiduals(input, &plotted.width, &plotted.height);
  if (plotted.arrows.empty()) {
    return Status::Error(png_path + ": no residual with a known observed position to plot");
  }
  return plotted;
}

}  // namespace

Status RenderResidualVectors(const ReportInput& input, const std::string& png_path,
                             nlohmann::json* summary) {
  StatusOr<PlottedResiduals> placed = PlacedResidualsToPlot(input, png_path);
  if (!placed.ok()) return placed.status();
  const auto& [arrows, width, height] = *placed;
  // Magnify so that an RMS-long vector is 2 % of the image width, but at most
  // half the mean spacing of the points (sqrt(W H / N)), so arrows stay apart.
  double square_sum = 0.0;
  for (const Arrow& arrow : arrows) square_sum += arrow.v_px.squaredNorm();
  const double rms_norm = std::sqrt(square_sum / arrows.size());
  const double spacing = std::sqrt(width * height / arrows.size());
  const double typical_length = std::min(0.02 * width, 0.5 * spacing);
  const double magnification = rms_norm > 0.0 ? typical_length / rms_norm : 1.0;
  const double max_norm = MaxResidualPx(input.residuals);
  std::ostringstream title;
  title << "residual vectors f(x^) - l at the observed points (" << static_cast<int>(width)
        << " x " << static_cast<int>(height) << " px), magnified x" << Format(magnification, 1)
        << "; RMS " << Format(rms_norm, 3) << " px, longest " << Format(max_norm, 3) << " px";
  ROBOCAL_RETURN_IF_ERROR(
      DrawArrowImage(arrows, width, height, magnification, title.str(), 1.0, png_path));
  (*summary)["vectors"] = arrows.size();
  (*summary)["magnification"] = magnification;
  (*summary)["max_residual_px"] = max_norm;
  (*summary)["image_size_px"] = {static_cast<int>(width), static_cast<int>(height)};
  return Status::Ok();
}

namespace {

Status RenderField(const ReportInput& input, const std::string& what, const std::string& png_path,
                   nlohmann::json* summary) {
  StatusOr<PlottedResiduals> placed = PlacedResidualsToPlot(input, png_path);
  if (!placed.ok()) return placed.status();
  const auto& [arrows, width, height] = *placed;
  const std::vector<ResidualCell> cells =
      BinResiduals(input.residuals, width, height, kFieldColumns);
  if (cells.empty()) {
    return Status::Error(png_path + ": no cell with " + std::to_string(kMinPointsPerCell) +
                         " or more residuals");
  }
  std::vector<Arrow> means;
  double max_mean = 0.0;
  const double cell_size = width / kFieldColumns;
  for (const ResidualCell& cell : cells) {
    means.push_back({cell.centre_px, cell.mean_v_px});
    max_mean = std::max(max_mean, cell.mean_v_px.norm());
  }
  // The longest mean vector spans 0.8 cells.
  const double magnification = max_mean > 0.0 ? 0.8 * cell_size / max_mean : 1.0;
  std::ostringstream title;
  title << what << "mean residual per cell (" << kFieldColumns << " columns, >= "
        << kMinPointsPerCell << " points each), magnified x" << Format(magnification, 1)
        << "; largest mean " << Format(max_mean, 3) << " px";
  ROBOCAL_RETURN_IF_ERROR(
      DrawArrowImage(means, width, height, magnification, title.str(), 2.0, png_path));
  (*summary)["cells"] = cells.size();
  (*summary)["magnification"] = magnification;
  (*summary)["max_mean_residual_px"] = max_mean;
  return Status::Ok();
}

}  // namespace

Status RenderResidualField(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary) {
  return RenderField(input, "", png_path, summary);
}

Status RenderStationResidualField(const ReportInput& input, int station,
                                  const std::string& png_path, nlohmann::json* summary) {
  ReportInput of_station = input;
  of_station.residuals.clear();
  for (const ResidualRow& row : input.residuals) {
    if (row.station == station) of_station.residuals.push_back(row);
  }
  (*summary)["station"] = station;
  return RenderField(of_station, "station " + std::to_string(station) + ": ", png_path, summary);
}

}  // namespace robocal::report
