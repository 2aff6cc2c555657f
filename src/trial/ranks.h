#pragma once
/// @file
/// A campaign spread over the ranks of an MPI job, as the campaign sees
/// them (the MPI library itself is behind this, in src/cluster). Rank 0
/// owns the campaign folder and merges; every other rank runs its share of
/// the trials in its own process and sends each trial's rows to rank 0.
///
/// One rank a core, no worker processes under a rank but rank 0's one:
/// Open MPI documents fork() after MPI_Init as unsupported, so rank 0 forks
/// its worker before it joins the job, and the other ranks run their trials
/// themselves. Trial i's seed is derived from the campaign seed and i, never
/// from a rank, and rank 0 merges in trial order: the files are the same for
/// any number of ranks.

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace mearm::trial {

/// One trial's rows as a worker writes them (its trials.csv line, its
/// timing.csv line, its routes.csv lines), received from a rank.
struct RankTrial {
  int trial = 0;
  std::string rows;
};

class CampaignRanks {
 public:
  virtual ~CampaignRanks() = default;
  /// Rank 0 gives `value`; every rank returns rank 0's value.
  virtual long long Broadcast(long long value) = 0;
  /// To rank 0: a trial's rows (blocks until rank 0 takes them).
  virtual void SendTrial(const RankTrial& trial) = 0;
  /// On rank 0: a trial another rank sent, when one has arrived.
  virtual std::optional<RankTrial> TryReceive() = 0;
  /// Prints `line` on stderr and ends the whole job with `exit_code`.
  [[noreturn]] virtual void Abort(const std::string& line, int exit_code) = 0;
};

/// Joins the job (MPI_Init): called once, after any worker is forked.
using JoinRanks = std::function<std::unique_ptr<CampaignRanks>()>;

}  // namespace mearm::trial
