#pragma once
/// @file
/// The folder a command writes its results into, checked before anything is
/// written there: it may be new, empty, or hold only what the same command
/// writes (its results, their journals and temporaries), which a new run
/// replaces file by file, atomically. A folder holding anything else —
/// another command's results, a user's files — is refused unless forced.

#include <stdexcept>
#include <string>
#include <vector>

namespace mearm::io {

/// Bad input: the folder cannot take the command's results.
class OutputDirRefused : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct OutputDirRules {
  std::string option;                  ///< how the user named it, e.g. "sort: --out"
  std::vector<std::string> own_names;  ///< names the command writes (fnmatch patterns: "*.mp4", "plots")
  bool force = false;                  ///< --force: take a folder holding other files
};

/// Checks `dir` can take the results (throws OutputDirRefused with one line
/// naming the folder, the first foreign entry and the fix); writes nothing.
void CheckOutputDir(const std::string& dir, const OutputDirRules& rules);

/// Checks that a file can be created at `path` (its folder exists — or,
/// with `folder_made_when_written`, can be made — and is writable; the path
/// is not a folder); throws OutputDirRefused naming `option` and the path.
/// Writes nothing.
void CheckWritableFile(const std::string& path, const std::string& option, bool folder_made_when_written = false);

}  // namespace mearm::io
