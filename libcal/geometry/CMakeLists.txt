# geometry: rigid transformations (eq. 1) and ellipse fitting.
robocal_add_module(NAME geometry
  SOURCES
    src/rigid3.cc
    src/ellipse_fit.cc
    src/surface_index.cc
  PUBLIC_LIBRARIES Eigen3::Eigen)
