// Where a process stands in an MPI job, from the launcher's variables: a
// rank below a size, both or neither, every other value refused by name.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "cluster/job_place.h"

namespace mearm::cluster {
namespace {

class Env {
 public:
  Env(const char* rank, const char* size) {
    Set("OMPI_COMM_WORLD_RANK", rank);
    Set("OMPI_COMM_WORLD_SIZE", size);
  }
  ~Env() {
    unsetenv("OMPI_COMM_WORLD_RANK");
    unsetenv("OMPI_COMM_WORLD_SIZE");
  }

 private:
  static void Set(const char* name, const char* value) {
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
};

std::string Refusal(const char* rank, const char* size) {
  const Env env(rank, size);
  try {
    PlaceFromEnvironment();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(JobPlace, WithoutMpirunThisIsRankZeroOfOne) {
  const Env env(nullptr, nullptr);
  const JobPlace p = PlaceFromEnvironment();
  EXPECT_EQ(p.rank, 0);
  EXPECT_EQ(p.ranks, 1);
  EXPECT_FALSE(p.launched);
}

TEST(JobPlace, MpirunsVariablesGiveTheRankAndTheSize) {
  const Env env("2", "3");
  const JobPlace p = PlaceFromEnvironment();
  EXPECT_EQ(p.rank, 2);
  EXPECT_EQ(p.ranks, 3);
  EXPECT_TRUE(p.launched);
  const Env last("65535", "65536");
  EXPECT_EQ(PlaceFromEnvironment().rank, 65535);
}

TEST(JobPlace, EveryOtherValueIsRefusedNamingTheVariable) {
  EXPECT_NE(Refusal("3", "3").find("OMPI_COMM_WORLD_RANK=3 must be below OMPI_COMM_WORLD_SIZE=3"), std::string::npos);
  EXPECT_NE(Refusal("0", nullptr).find("OMPI_COMM_WORLD_SIZE is not set"), std::string::npos);
  EXPECT_NE(Refusal(nullptr, "2").find("OMPI_COMM_WORLD_RANK is not set"), std::string::npos);
  for (const char* bad : {"", "x", "1.5", "-1", "1e3", "2 ", "99999999999999999999", "65536"}) {
    EXPECT_NE(Refusal(bad, "4").find("OMPI_COMM_WORLD_RANK='" + std::string(bad) + "' must be an integer"),
              std::string::npos)
        << bad;
  }
  for (const char* bad : {"0", "nan", "65537", "+"}) {
    EXPECT_NE(Refusal("0", bad).find("OMPI_COMM_WORLD_SIZE='" + std::string(bad) + "'"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace mearm::cluster
