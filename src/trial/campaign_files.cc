#include "trial/campaign_files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/journal.h"
#include "trial/outputs.h"
#include "trial/run_trial.h"
#include "trial/summary.h"

namespace mearm::trial {

namespace {

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') cells.emplace_back();
    else cells.back() += c;
  }
  return cells;
}

// The leading integer cell of a row; -1 when it is not one.
long LeadingInt(const std::string& cell) {
  long v = -1;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return ec == std::errc() && end == cell.data() + cell.size() && v >= 0 ? v : -1;
}

int ColumnOf(const std::string& header, const std::string& name) {
  const std::vector<std::string> cells = Cells(header);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] == name) return static_cast<int>(i);
  }
  return -1;
}

io::WholeLines LinesWithHeader(const std::string& path, const std::string& header, std::vector<std::string>* notes) {
  io::WholeLines lines = io::ReadWholeLines(path);
  if (lines.lines.empty() || lines.lines.front() + "\n" != header) {
    throw TrialError(path + ": its header is not this version's campaign file: start the campaign again in another --out");
  }
  if (lines.torn) notes->push_back(path + ": dropped a torn last line");
  return lines;
}

}  // namespace

std::string Fingerprint(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string ReadFileBytes(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw TrialError(what + " " + path + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrialError(what + " " + path + ": cannot read it");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

KeptRows KeepAgreeingRows(const std::string& trials_path, const std::string& routes_path,
                          const std::string& timing_path) {
  KeptRows kept;
  const io::WholeLines trials = LinesWithHeader(trials_path, TrialsCsvHeader(), &kept.notes);
  const io::WholeLines routes = LinesWithHeader(routes_path, RoutesCsvHeader(Backend::kSim), &kept.notes);
  const int routes_col = ColumnOf(trials.lines.front(), "routes");
  const std::size_t width = Cells(trials.lines.front()).size();
  std::size_t r = 1;
  for (std::size_t i = 1; i < trials.lines.size(); ++i) {
    const std::vector<std::string> cells = Cells(trials.lines[i]);
    const long want = cells.size() == width ? LeadingInt(cells[static_cast<std::size_t>(routes_col)]) : -1;
    if (want < 0 || LeadingInt(cells[0]) != kept.trials) break;
    std::size_t j = r;
    while (j < routes.lines.size() && LeadingInt(Cells(routes.lines[j])[0]) == kept.trials) ++j;
    if (static_cast<long>(j - r) != want) break;
    kept.trials_rows += trials.lines[i] + "\n";
    for (; r < j; ++r) kept.routes_rows += routes.lines[r] + "\n";
    ++kept.trials;
  }
  const std::size_t dropped_trials = trials.lines.size() - 1 - static_cast<std::size_t>(kept.trials);
  if (dropped_trials > 0 || r < routes.lines.size()) {
    kept.notes.push_back("trials from " + std::to_string(kept.trials) + " on run again (" + std::to_string(dropped_trials) +
                         " trials.csv and " + std::to_string(routes.lines.size() - r) +
                         " routes.csv rows did not agree, or were incomplete)");
  }
  std::error_code ec;
  if (std::filesystem::exists(timing_path, ec)) {
    for (const std::string& line : io::ReadWholeLines(timing_path).lines) {
      const long t = LeadingInt(Cells(line)[0]);
      if (t >= 0 && t < kept.trials) kept.timing_rows += line + "\n";
    }
  }
  return kept;
}

FolderLock::FolderLock(const std::string& folder, const std::string& folder_option) {
  // The folder itself is locked (flock on its descriptor): no file is left in it.
  fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw TrialError(folder_option + ": cannot open it: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw TrialError(folder_option + ": another campaign is running there: wait for it to end, or pick another --out");
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace mearm::trial
