#include "io/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "io/atomic_file.h"

namespace mearm::io {

std::string PartialPath(const std::string& path) { return path + ".partial"; }

Journal::Journal(std::string path, std::string_view initial) : path_(std::move(path)) {
  const std::string partial = PartialPath(path_);
  WriteFileAtomically(partial, initial);
  fd_ = ::open(partial.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw WriteError(detail::WriteErrorText(partial, errno));
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::Append(std::string_view rows) {
  if (fd_ < 0) throw WriteError(PartialPath(path_) + ": the journal is closed");
  if (!detail::WriteAll(fd_, rows)) throw WriteError(detail::WriteErrorText(PartialPath(path_), errno));
}

void Journal::Commit() {
  const std::string partial = PartialPath(path_);
  const bool synced = ::fsync(fd_) == 0;
  const int e = errno;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!synced || !closed) throw WriteError(detail::WriteErrorText(partial, synced ? errno : e));
  detail::RenameOver(partial, path_);
}

WholeLines ReadWholeLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read it");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw std::runtime_error(path + ": cannot read it");
  WholeLines out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      out.torn = true;
      break;
    }
    out.lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

}  // namespace mearm::io
