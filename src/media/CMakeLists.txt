# Image and video files (OpenCV's imgcodecs and videoio) in a module loaded
# on first use, so that the ~220 libraries they pull in are not loaded by
# every command at start-up (codecs.h).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
add_library(mearm_media_codecs MODULE codecs_module.cc)
target_include_directories(mearm_media_codecs PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mearm_media_codecs PRIVATE opencv_core opencv_imgcodecs opencv_videoio mearm::warnings)
set_target_properties(mearm_media_codecs PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                                                    CXX_VISIBILITY_PRESET hidden)

mearm_add_library(media SOURCES codecs.cc DEPS opencv_core PRIVATE_DEPS ${CMAKE_DL_LIBS})
target_compile_definitions(mearm_media PRIVATE MEARM_MEDIA_MODULE_PATH="$<TARGET_FILE:mearm_media_codecs>")
add_dependencies(mearm_media mearm_media_codecs)
