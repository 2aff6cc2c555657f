#pragma once
/// @file
/// What a library prints on standard error while it reads a user's file
/// (libpng's "bad adaptive filter value", FFmpeg's "moov atom not found"),
/// held back for the one line of our own error instead of cluttering the
/// terminal:
///
///     io::CapturedStderr quiet;
///     cv::Mat m = cv::imread(path);
///     if (m.empty()) throw Error(path + ": cannot read it" + quiet.InParentheses());
///
/// File descriptor 2 points at an unlinked temporary file while this lives
/// (any thread's writes to it are held too, so keep the scope short).

#include <string>

namespace mearm::io {

class CapturedStderr {
 public:
  CapturedStderr();
  ~CapturedStderr();  ///< fd 2 restored
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;
  /// The first line written so far, trimmed (at most 160 characters); empty when none.
  std::string FirstLine() const;
  /// " (FIRST LINE)", or "" when nothing was written.
  std::string InParentheses() const;

 private:
  int saved_fd_ = -1, temp_fd_ = -1;
};

}  // namespace mearm::io
