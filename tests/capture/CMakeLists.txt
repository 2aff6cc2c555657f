mearm_add_test(capture_test SOURCES frame_sources_test.cc DEPS mearm::capture opencv_imgcodecs opencv_videoio)
