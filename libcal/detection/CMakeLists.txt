# detection: image captures to observations and the circle-centre bias
# correction (paper Section 5.6).
robocal_add_module(NAME detection
  SOURCES
    src/circle_bias.cc
    src/image_observations.cc
  DEPENDS util geometry sensor scene adjustment render)
