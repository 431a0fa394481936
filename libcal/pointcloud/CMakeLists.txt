# pointcloud: reading PLY / PCD point clouds (through PCL's pcl::io, used
# privately: no PCL type appears in a header) and writing binary PLY
# (docs/dataset-format.md "Point clouds").
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
robocal_add_module(NAME pointcloud
  SOURCES
    src/point_cloud_headers.cc
    src/point_cloud_io.cc
  DEPENDS util
  PUBLIC_LIBRARIES Eigen3::Eigen
  PRIVATE_LIBRARIES pcl_common pcl_io)
if(TARGET robocal_cal_pointcloud)
  target_include_directories(robocal_cal_pointcloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()
