#pragma once
/// @file
/// A campaign folder's files as a resumable whole: the configuration's
/// fingerprint (by content), the rows kept from a stopped run (torn lines
/// dropped, trials.csv and routes.csv agreeing trial by trial), and the lock
/// that lets one process write there at a time.

#include <cstdint>
#include <string>
#include <vector>

#include "core/json.h"

namespace mearm::trial {

/// The campaign CSVs, and what each of their cells may hold.
enum class CampaignCsv { kTrials, kRoutes };

/// The header montecarlo writes for `kind` (ending in '\n').
std::string CampaignCsvHeader(CampaignCsv kind);

/// Throws TrialError "PATH: column N is 'X' ..." unless `header` (no '\n')
/// is the one montecarlo writes: an added, missing or renamed column is named.
void CheckCampaignHeader(CampaignCsv kind, const std::string& path, const std::string& header);

/// Throws TrialError "PATH:LINE: COLUMN: 'CELL' must be ..." for a row of
/// the wrong width or a cell montecarlo never writes (not a number, not
/// finite, negative where it cannot be, a step that is not pick or place).
void CheckCampaignRow(CampaignCsv kind, const std::string& path, std::size_t line, const std::vector<std::string>& cells);

/// Splits a CSV line at every comma ("a,b," is three cells, the last empty).
std::vector<std::string> SplitCsvLine(const std::string& line);

/// FNV-1a, 64 bits, as 16 hex digits: a fingerprint, not a security hash.
std::string Fingerprint(const std::string& bytes);

/// Reads a whole file; throws TrialError naming `what` and the path.
std::string ReadFileBytes(const std::string& path, const std::string& what);

/// What a stopped campaign keeps: its first `trials` trials, whose rows in
/// trials.csv and routes.csv agree (a trial's `routes` count is the number
/// of its rows in routes.csv, trials numbered first, first + 1... in order), and
/// what was dropped, in words.
struct KeptRows {
  int trials = 0;
  std::string trials_rows, routes_rows, timing_rows;  ///< whole lines, each ending in '\n'
  std::vector<std::string> notes;
};

/// `*_path`: the files to keep rows from (a journal or a complete file;
/// `timing_path` may be missing); their trials are numbered from
/// `first_trial` (a slice's). Throws TrialError for a file of another
/// kind (its header is not this version's).
KeptRows KeepAgreeingRows(const std::string& trials_path, const std::string& routes_path,
                          const std::string& timing_path, int first_trial = 0);

/// An exclusive lock on the folder `folder` (flock on its descriptor; no
/// file is made), held while this lives; throws TrialError naming
/// `folder_option` when another process holds it.
class FolderLock {
 public:
  FolderLock(const std::string& folder, const std::string& folder_option);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace mearm::trial
