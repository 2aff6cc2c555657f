#include "io/output_dir.h"

#include <fnmatch.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace mearm::io {

namespace fs = std::filesystem;

namespace {

// A name the command wrote: one of its own, its journal (NAME.partial) or a
// temporary of either (.NAME.tmp-PID[.ext], .NAME.partial.tmp-PID: what a
// writer killed mid-write leaves).
bool IsOwn(const std::string& name, const OutputDirRules& rules) {
  auto matches = [&name](const std::string& pattern) { return fnmatch(pattern.c_str(), name.c_str(), 0) == 0; };
  for (const std::string& own : rules.own_names) {
    const fs::path p(own);
    const std::string temp = "." + own + ".tmp-*", journal_temp = "." + own + ".partial.tmp-*";
    const std::string temp_keeping_extension = "." + p.stem().string() + ".tmp-*" + p.extension().string();
    if (matches(own) || matches(own + ".partial") || matches(temp) || matches(journal_temp) ||
        matches(temp_keeping_extension)) {
      return true;
    }
  }
  return false;
}

// The nearest folder at or above `p` that exists.
fs::path ExistingAncestor(fs::path p) {
  std::error_code ec;
  if (p.empty()) p = ".";
  p = fs::absolute(p, ec);
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  return p;
}

void CheckCanCreateIn(const std::string& what, const fs::path& target) {
  const fs::path at = ExistingAncestor(target);
  std::error_code ec;
  if (!fs::is_directory(at, ec)) {
    throw OutputDirRefused(what + ": " + at.string() + " is a file, not a folder: pick another path");
  }
  if (::access(at.c_str(), W_OK | X_OK) != 0) {
    throw OutputDirRefused(what + ": cannot write in " + at.string() + ": " + std::strerror(errno) +
                           ": pick a folder you can write to");
  }
}

}  // namespace

void CheckOutputDir(const std::string& dir, const OutputDirRules& rules) {
  const std::string what = rules.option + " " + dir;
  if (dir.empty()) throw OutputDirRefused(rules.option + ": empty path: give a folder");
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    CheckCanCreateIn(what, fs::path(dir));
    return;
  }
  if (!fs::is_directory(dir, ec)) throw OutputDirRefused(what + ": is a file, not a folder: pick another path");
  CheckCanCreateIn(what, fs::path(dir));
  if (rules.force) return;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!IsOwn(name, rules)) {
      throw OutputDirRefused(what + ": holds " + name + ", which this command does not write: pick another folder, "
                             "or add --force to write beside it");
    }
  }
  if (ec) throw OutputDirRefused(what + ": cannot list it: " + ec.message());
}

void CheckWritableFile(const std::string& path, const std::string& option, bool folder_made_when_written) {
  const std::string what = option + " " + path;
  if (path.empty()) throw OutputDirRefused(option + ": empty path: give a file");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw OutputDirRefused(what + ": is a folder: give a file's path");
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputDirRefused(what + ": cannot write it: " + std::strerror(errno));
  }
  const fs::path folder = fs::path(path).parent_path();
  if (!folder_made_when_written && !folder.empty() && !fs::is_directory(folder, ec)) {
    throw OutputDirRefused(what + ": the folder " + folder.string() + " is not there: make it first, or pick another path");
  }
  CheckCanCreateIn(what, folder);
}

}  // namespace mearm::io
