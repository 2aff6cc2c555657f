// CampaignRanks over Open MPI: a trial's rows as one message to rank 0
// (tag kTrialTag: the trial number, 4 bytes, then the rows), and rank 0's
// resume point broadcast to every rank.
#include <mpi.h>

#include <cstdint>
#include <deque>
#include <cstdlib>
#include <optional>
#include <string>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "cluster/job_place.h"

namespace mearm::cluster {

namespace {

constexpr int kTrialTag = 17;

class MpiRanks final : public trial::CampaignRanks {
 public:
  explicit MpiRanks(const JobPlace& place) {
    MPI_Init(nullptr, nullptr);
    int rank = 0, size = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (rank != place.rank || size != place.ranks) {
      Abort("mearm: MPI says rank " + std::to_string(rank) + " of " + std::to_string(size) + ", but the environment said " +
                std::to_string(place.rank) + " of " + std::to_string(place.ranks) + ": start ranks with Open MPI's mpirun",
            2);
    }
  }
  ~MpiRanks() override {
    for (Pending& p : pending_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
    MPI_Finalize();
  }

  long long Broadcast(long long value) override {
    MPI_Bcast(&value, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    return value;
  }

  // Sent without waiting (rank 0 may be running a trial of its own): the
  // message is kept until MPI has delivered it.
  void SendTrial(const trial::RankTrial& t) override {
    pending_.push_back({std::vector<char>(sizeof(std::int32_t) + t.rows.size()), MPI_REQUEST_NULL});
    Pending& p = pending_.back();
    const std::int32_t trial = t.trial;
    std::memcpy(p.message.data(), &trial, sizeof trial);
    std::memcpy(p.message.data() + sizeof trial, t.rows.data(), t.rows.size());
    MPI_Isend(p.message.data(), static_cast<int>(p.message.size()), MPI_CHAR, 0, kTrialTag, MPI_COMM_WORLD, &p.request);
    while (!pending_.empty()) {  // forget those delivered
      int delivered = 0;
      MPI_Test(&pending_.front().request, &delivered, MPI_STATUS_IGNORE);
      if (!delivered) break;
      pending_.pop_front();
    }
  }

  std::optional<trial::RankTrial> TryReceive() override {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTrialTag, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) return std::nullopt;
    int bytes = 0;
    MPI_Get_count(&status, MPI_CHAR, &bytes);
    std::vector<char> message(static_cast<std::size_t>(bytes));
    MPI_Recv(message.data(), bytes, MPI_CHAR, status.MPI_SOURCE, kTrialTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::int32_t trial = -1;
    if (message.size() < sizeof trial) {
      Abort("mearm: rank " + std::to_string(status.MPI_SOURCE) + " sent a trial message of " + std::to_string(bytes) +
                " bytes: stopped",
            1);
    }
    std::memcpy(&trial, message.data(), sizeof trial);
    return trial::RankTrial{.trial = trial, .rows = std::string(message.begin() + sizeof trial, message.end())};
  }

  struct Pending {
    std::vector<char> message;
    MPI_Request request;
  };
  std::deque<Pending> pending_;

  [[noreturn]] void Abort(const std::string& line, int exit_code) override {
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, exit_code);
    std::_Exit(exit_code);  // MPI_Abort does not return; if it did, still end
  }
};

}  // namespace

bool HaveMpi() { return true; }

std::unique_ptr<trial::CampaignRanks> JoinMpiJob(const JobPlace& place) { return std::make_unique<MpiRanks>(place); }

}  // namespace mearm::cluster
