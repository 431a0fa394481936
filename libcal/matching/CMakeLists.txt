# matching: surface-based matching of 3D scans with a surface target and the
# scan preprocessing of paper Section 6.5 (docs/matching.md). PCL (features,
# registration, filters, segmentation) is used inside, never in a public
# header.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search features filters sample_consensus
             segmentation registration)
robocal_add_module(NAME matching
  SOURCES
    src/face_geometry.cc
    src/surface_sampling.cc
    src/point_to_plane_icp.cc
    src/point_to_surface_icp.cc
    src/global_matching.cc
    src/plane_anchored_starts.cc
    src/scan_preprocessing.cc
    src/scan_matching.cc
  DEPENDS util geometry sensor
  PUBLIC_LIBRARIES Eigen3::Eigen
  PRIVATE_LIBRARIES ${PCL_LIBRARIES})
target_include_directories(robocal_cal_matching SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
