#pragma once
/// @file
/// A result written row by row while it runs: the rows go to PATH.partial,
/// each flushed to the file as it comes (whole rows only, one write each),
/// and PATH.partial is renamed over PATH when the run ends. A run killed at
/// any moment keeps every row it wrote in PATH.partial, and an earlier PATH
/// is not touched until the new one is whole.

#include <string>
#include <string_view>
#include <vector>

namespace mearm::io {

std::string PartialPath(const std::string& path);

class Journal {
 public:
  /// Starts PATH.partial holding `initial` (a header, or the rows a resumed
  /// run keeps), written atomically. Throws WriteError naming the file.
  Journal(std::string path, std::string_view initial);
  ~Journal();  ///< leaves PATH.partial, with every row appended, when not committed
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Appends whole rows (each ending in '\n') and flushes them to the file.
  void Append(std::string_view rows);
  /// Flushes to disk and renames PATH.partial over PATH. Throws WriteError.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// A text file's whole lines. A last line without its newline (a write torn
/// by a crash) is not among them: `torn` says it was there.
struct WholeLines {
  std::vector<std::string> lines;
  bool torn = false;
};
/// Throws std::runtime_error naming `path` when it cannot be read.
WholeLines ReadWholeLines(const std::string& path);

}  // namespace mearm::io
