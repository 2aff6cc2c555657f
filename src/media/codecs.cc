#include "media/codecs.h"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include "media/codecs_table.h"

#ifndef MEARM_MEDIA_MODULE_PATH
#define MEARM_MEDIA_MODULE_PATH ""
#endif

namespace mearm::media {

namespace {

constexpr const char* kModuleName = "libmearm_media_codecs.so";

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// $MEARM_MEDIA_MODULE, else beside the executable, else the build's.
std::vector<std::string> Candidates() {
  if (const char* env = std::getenv("MEARM_MEDIA_MODULE"); env != nullptr && *env != '\0') return {env};
  std::vector<std::string> paths;
  if (const std::string dir = ExecutableDir(); !dir.empty()) paths.push_back(dir + "/" + kModuleName);
  if (*MEARM_MEDIA_MODULE_PATH != '\0') paths.emplace_back(MEARM_MEDIA_MODULE_PATH);
  return paths;
}

const CodecsTable* Load() {
  std::string tried, why;
  for (const std::string& path : Candidates()) {
    tried += (tried.empty() ? "" : ", ") + path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* e = dlerror();
      why = e != nullptr ? e : "dlopen failed";
      continue;
    }
    using Entry = const CodecsTable* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, kCodecsTableSymbol));
    const CodecsTable* table = entry != nullptr ? entry() : nullptr;
    if (table != nullptr && table->version == kCodecsTableVersion) return table;
    why = path + " is not this build's (no table version " + std::to_string(kCodecsTableVersion) + ")";
  }
  throw MediaError(std::string("image and video files need ") + kModuleName + " (looked at " + tried + ")" +
                   (why.empty() ? "" : ": " + why) +
                   ": rebuild (cmake --build build), or set MEARM_MEDIA_MODULE to the module's path");
}

// Set once the table is in; read from any thread (CodecsLoaded).
std::atomic<bool> loaded{false};

const CodecsTable& Codecs() {
  static const CodecsTable* table = Load();  // thread-safe, once
  loaded.store(true, std::memory_order_release);
  return *table;
}

}  // namespace

bool EncodeImage(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes) {
  return Codecs().encode(extension, image, bytes);
}

cv::Mat ReadColorImage(const std::string& path) { return Codecs().read_color(path); }

std::unique_ptr<VideoReader> VideoReader::OpenFile(const std::string& path) {
  return std::unique_ptr<VideoReader>(Codecs().open_file(path));
}

std::unique_ptr<VideoReader> VideoReader::OpenCamera(const std::string& device) {
  return std::unique_ptr<VideoReader>(Codecs().open_camera(device));
}

std::unique_ptr<VideoWriter> VideoWriter::Open(const std::string& path, const char (&fourcc)[5], double fps,
                                               cv::Size size) {
  return std::unique_ptr<VideoWriter>(Codecs().open_writer(path, fourcc, fps, size));
}

bool CodecsLoaded() { return loaded.load(std::memory_order_acquire); }

}  // namespace mearm::media
