# render: images of a target through any camera model, and the exact
# distortion-free homography renderer (docs/rendering.md).
robocal_add_module(NAME render
  SOURCES
    src/image_renderer.cc
    src/homography_renderer.cc
  DEPENDS util geometry sensor
  PRIVATE_LIBRARIES ${OpenCV_LIBS})
