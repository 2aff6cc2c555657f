mearm_add_test(media_test SOURCES codecs_test.cc DEPS mearm::media)
