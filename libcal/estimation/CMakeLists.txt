# estimation: the adjustment machinery shared by every functional model
# (adjustment_problem.h: parameter blocks, residual terms, solve, threaded
# linearisation; adjustment_statistics.h: sigma0, C_xx, Gruen's test;
# degeneracy.h), and plate pose by PnP.
robocal_add_module(NAME estimation
  SOURCES
    src/adjustment_problem.cc
    src/adjustment_statistics.cc
    src/compressed_term_cost.cc
    src/pointwise_robust_cost.cc
    src/degeneracy.cc
    src/plate_pose.cc
    src/sigma_step_criterion.cc
  DEPENDS util geometry kinematics sensor scene
  PUBLIC_LIBRARIES Ceres::ceres
  PRIVATE_LIBRARIES ${OpenCV_LIBS})
