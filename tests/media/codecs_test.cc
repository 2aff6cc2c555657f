// The image and video codecs, in the module media/ loads on first use: not
// loaded before, working after, and a missing module named in one line.
#include "media/codecs.h"

#include <link.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace mearm::media {
namespace {

bool LibraryLoaded(const std::string& name) {
  struct Search {
    std::string name;
    bool found = false;
  } search{name};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto* s = static_cast<Search*>(data);
        if (info->dlpi_name != nullptr && std::string(info->dlpi_name).find(s->name) != std::string::npos) s->found = true;
        return 0;
      },
      &search);
  return search.found;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mearm_media_" + std::to_string(getpid()) + "_" + name)).string();
}

cv::Mat Pattern() {
  cv::Mat m(48, 64, CV_8UC3);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 5, (x + y) % 256);
  }
  return m;
}

TEST(Codecs, AreLoadedOnlyWhenAnImageIsTouchedAndThenRoundTripAPng) {
  EXPECT_FALSE(LibraryLoaded("libopencv_imgcodecs"));
  EXPECT_FALSE(LibraryLoaded("libopencv_videoio"));
  EXPECT_FALSE(LibraryLoaded("libavcodec"));
  EXPECT_FALSE(CodecsLoaded());

  const cv::Mat image = Pattern();
  std::vector<unsigned char> png;
  ASSERT_TRUE(EncodeImage(".png", image, &png));
  EXPECT_TRUE(CodecsLoaded());
  EXPECT_TRUE(LibraryLoaded("libmearm_media_codecs.so"));
  EXPECT_TRUE(LibraryLoaded("libopencv_imgcodecs"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");

  const std::string path = TempPath("pattern.png");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), static_cast<long>(png.size()));
  const cv::Mat back = ReadColorImage(path);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);  // PNG is lossless
  EXPECT_TRUE(ReadColorImage(path + ".missing").empty());
  std::filesystem::remove(path);
}

TEST(Codecs, AVideoWrittenIsReadBackWithEveryFrame) {
  const std::string path = TempPath("clip.mp4");
  {
    const std::unique_ptr<VideoWriter> writer = VideoWriter::Open(path, "avc1", 10.0, cv::Size(64, 48));
    ASSERT_NE(writer, nullptr);
    for (int i = 0; i < 7; ++i) writer->Write(Pattern());
    writer->Close();
  }
  const std::unique_ptr<VideoReader> reader = VideoReader::OpenFile(path);
  ASSERT_NE(reader, nullptr);
  EXPECT_EQ(reader->Get(VideoProperty::kFrameCount), 7.0);
  EXPECT_EQ(reader->Get(VideoProperty::kFrameWidth), 64.0);
  cv::Mat frame;
  int frames = 0;
  while (reader->Read(&frame) && !frame.empty()) ++frames;
  EXPECT_EQ(frames, 7);
  EXPECT_EQ(VideoReader::OpenFile(path + ".missing"), nullptr);
  EXPECT_EQ(VideoWriter::Open("/proc/no/such/folder/clip.mp4", "avc1", 10.0, cv::Size(64, 48)), nullptr);
  std::filesystem::remove(path);
}

// The module is loaded once a process: the missing one is tried in a fresh
// one, this binary again running this case with MEARM_MEDIA_TEST_CHILD set.
TEST(Codecs, AMissingModuleIsOneLineNamingItAndWhatToDo) {
  if (std::getenv("MEARM_MEDIA_TEST_CHILD") != nullptr) {
    try {
      std::vector<unsigned char> png;
      EncodeImage(".png", Pattern(), &png);
      std::printf("\nwhy: loaded\n");
    } catch (const MediaError& e) {
      std::printf("\nwhy: %s\n", e.what());
    }
    return;
  }
  const std::string command =
      "MEARM_MEDIA_TEST_CHILD=1 MEARM_MEDIA_MODULE=/nonexistent/libmearm_media_codecs.so /proc/" +
      std::to_string(getpid()) + "/exe --gtest_filter=Codecs.AMissingModuleIsOneLineNamingItAndWhatToDo";
  FILE* child = popen(command.c_str(), "r");
  ASSERT_NE(child, nullptr);
  std::string out;
  char buf[512];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, child)) > 0;) out.append(buf, n);
  pclose(child);
  EXPECT_NE(out.find("\nwhy: image and video files need libmearm_media_codecs.so (looked at "
                     "/nonexistent/libmearm_media_codecs.so): rebuild (cmake --build build), or set "
                     "MEARM_MEDIA_MODULE to the module's path\n"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace mearm::media
