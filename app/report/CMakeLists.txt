# robocal_report: the Qt-free VTK offscreen report renderer (PNG + JSON),
# docs/report.md. Debian's VTK 9.1 renders through GLX, so the renderer
# starts its own Xvfb when no X display is reachable (offscreen_display.cc).
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingContextOpenGL2
  InteractionStyle IOImage RenderingAnnotation ChartsCore ViewsContext2D FiltersCore)

add_library(robocal_report STATIC
  report_input.cc
  residual_statistics.cc
  offscreen_display.cc
  vtk_output.cc
  residual_profiles.cc
  cell_geometry.cc
  scene_primitives.cc
  scan_scene.cc
  scene_view.cc
  scan_residual_view.cc
  chart_helpers.cc
  residual_plots.cc
  profile_charts.cc
  correlation_heatmap.cc
  evaluation_bars.cc
  curve_charts.cc
  discovery_figures.cc
  report_html.cc
  report_renderer.cc
)
target_include_directories(robocal_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robocal_report
  PUBLIC cal nlohmann_json::nlohmann_json
  PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS robocal_report MODULES ${VTK_LIBRARIES})
robocal_enable_warnings(robocal_report)
