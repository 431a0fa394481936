# adjustment: the calibration problem and its Gauss-Markov solution (eq. 19,
# Sections 5.3-5.4, eqs. 26-27), the Gauss-Helmert solution for scans
# (eq. 28, Section 6.3), start values, result files.
robocal_add_module(NAME adjustment
  SOURCES
    src/pose_chain.cc
    src/reprojection_cost.cc
    src/finish_result.cc
    src/model_effects.cc
    src/gauss_markov.cc
    src/initialization.cc
    src/result_io.cc
    src/gross_errors.cc
    src/rejection_order.cc
    src/scan_plane_cost.cc
    src/scan_correspondence.cc
    src/scan_point_selection.cc
    src/gauss_helmert.cc
  DEPENDS util geometry kinematics sensor scene estimation
  PUBLIC_LIBRARIES Ceres::ceres
  PRIVATE_LIBRARIES ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
# The reprojection cost's Jet kernels (and the pose chain's Jets they use),
# without UBSan in sanitized trees
# (cmake/RobocalSanitizers.cmake, robocal_exclude_from_ubsan).
robocal_exclude_from_ubsan(src/pose_chain.cc)
robocal_exclude_from_ubsan(src/reprojection_cost.cc)
