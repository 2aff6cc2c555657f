# Camera frames from outside the twin: a USB camera (V4L2), a video file,
# an image, a folder of recorded frames; and recording them.
find_package(OpenCV REQUIRED COMPONENTS core)
mearm_add_library(capture
  SOURCES frame_sources.cc
  DEPS mearm::backend opencv_core
  PRIVATE_DEPS mearm::io mearm::media)
