#pragma once
/// @file
/// What libmearm_media_codecs.so exports: one table of functions, read by
/// codecs.cc. Internal to media/.

#include <string>
#include <vector>

#include "media/codecs.h"

namespace mearm::media {

struct CodecsTable {
  int version;
  bool (*encode)(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes);
  cv::Mat (*read_color)(const std::string& path);
  VideoReader* (*open_file)(const std::string& path);
  VideoReader* (*open_camera)(const std::string& device);
  VideoWriter* (*open_writer)(const std::string& path, const char* fourcc, double fps, cv::Size size);
};

inline constexpr int kCodecsTableVersion = 1;
inline constexpr const char* kCodecsTableSymbol = "mearm_media_codecs_table";

}  // namespace mearm::media
