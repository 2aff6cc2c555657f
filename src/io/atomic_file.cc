#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace mearm::io {

namespace detail {

bool WriteAll(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

std::string WriteErrorText(const std::string& path, int error_number) {
  return path + ": cannot write it: " + std::strerror(error_number) +
         " (check the folder, its permissions and the free space)";
}

void RenameOver(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    const int e = errno;
    std::remove(from.c_str());
    throw WriteError(WriteErrorText(to, e));
  }
  const std::string folder = std::filesystem::path(to).parent_path().string();
  const int dir = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);  // the rename itself reaches the disk
    ::close(dir);
  }
}

}  // namespace detail

namespace {

// "DIR/.NAME.tmp-PID" (with `extension` kept last when asked).
std::string TempName(const std::string& path, bool keep_extension) {
  const std::filesystem::path p(path);
  const std::string ext = keep_extension ? p.extension().string() : "";
  const std::string stem = keep_extension ? p.stem().string() : p.filename().string();
  const std::filesystem::path dir = p.parent_path();
  return (dir / ("." + stem + ".tmp-" + std::to_string(::getpid()) + ext)).string();
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view text) {
  const std::string tmp = TempName(path, false);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(detail::WriteErrorText(path, errno));
  const bool ok = detail::WriteAll(fd, text) && ::fsync(fd) == 0;
  const int e = errno;
  if (::close(fd) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw WriteError(detail::WriteErrorText(path, ok ? errno : e));
  }
  detail::RenameOver(tmp, path);
}

TempBeside::TempBeside(std::string path) : path_(std::move(path)), temp_(TempName(path_, true)) {}

TempBeside::~TempBeside() {
  if (!committed_ && !path_.empty()) std::remove(temp_.c_str());
}

void TempBeside::Commit() {
  const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(detail::WriteErrorText(path_, errno));
  const bool synced = ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  if (!synced) throw WriteError(detail::WriteErrorText(path_, e));
  detail::RenameOver(temp_, path_);
  committed_ = true;
}

}  // namespace mearm::io
