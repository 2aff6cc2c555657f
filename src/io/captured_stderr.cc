#include "io/captured_stderr.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace mearm::io {

CapturedStderr::CapturedStderr() {
  std::fflush(stderr);
  char name[] = "/tmp/mearm-stderr-XXXXXX";
  temp_fd_ = ::mkstemp(name);
  if (temp_fd_ < 0) return;  // nothing captured: the library's lines reach the terminal as before
  ::unlink(name);
  saved_fd_ = ::dup(STDERR_FILENO);
  if (saved_fd_ < 0 || ::dup2(temp_fd_, STDERR_FILENO) < 0) {
    if (saved_fd_ >= 0) ::close(saved_fd_);
    ::close(temp_fd_);
    saved_fd_ = temp_fd_ = -1;
  }
}

CapturedStderr::~CapturedStderr() {
  if (saved_fd_ < 0) return;
  std::fflush(stderr);
  ::dup2(saved_fd_, STDERR_FILENO);
  ::close(saved_fd_);
  ::close(temp_fd_);
}

std::string CapturedStderr::FirstLine() const {
  if (temp_fd_ < 0) return "";
  std::fflush(stderr);
  char buf[512];
  const ssize_t n = ::pread(temp_fd_, buf, sizeof buf, 0);
  if (n <= 0) return "";
  std::string text(buf, static_cast<std::size_t>(n));
  text = text.substr(0, text.find('\n'));
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  if (text.size() > 160) text = text.substr(0, 157) + "...";
  return text;
}

std::string CapturedStderr::InParentheses() const {
  const std::string line = FirstLine();
  return line.empty() ? "" : " (" + line + ")";
}

}  // namespace mearm::io
