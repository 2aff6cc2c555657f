#pragma once
/// @file
/// A file written whole or not at all: the text goes to a temporary file in
/// the same folder, which is flushed to disk and renamed over the path when
/// complete. A crash, a kill or a full disk leaves the old file or the new
/// one, never a torn one. Every write and close is checked.

#include <stdexcept>
#include <string>
#include <string_view>

namespace mearm::io {

/// A file that could not be written: the message names it and why (the
/// system's reason: "No space left on device", "Permission denied").
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `text` to `path` atomically. Throws WriteError naming `path`.
void WriteFileAtomically(const std::string& path, std::string_view text);

/// For writers that open the file themselves (a video, an image): a
/// temporary path beside `path` keeping its extension (the writer picks its
/// format by it), committed by rename or removed if never committed.
class TempBeside {
 public:
  explicit TempBeside(std::string path);
  ~TempBeside();
  TempBeside(const TempBeside&) = delete;
  TempBeside& operator=(const TempBeside&) = delete;
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  /// Checks the temporary file is there, flushes it to disk
  /// and renames it over `path`. Throws WriteError.
  void Commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

namespace detail {
/// Writes all of `text` to `fd` (retrying short writes); false on an error
/// (errno set).
bool WriteAll(int fd, std::string_view text);
/// "PATH: cannot write it: REASON (check the folder, its permissions and the free space)".
std::string WriteErrorText(const std::string& path, int error_number);
/// Renames `from` over `to` and syncs the folder; throws WriteError naming `to`.
void RenameOver(const std::string& from, const std::string& to);
}  // namespace detail

}  // namespace mearm::io
