// core/json.h keeps nlohmann::json's preconditions checked in every build:
// the misuse that crashed the report (a const json's operator[] on a missing
// key) stops with a message naming the check, not a read past the object.
#include <gtest/gtest.h>

#include "core/json.h"

namespace mearm::core {
namespace {

TEST(Json, AMissingKeyOfAConstObjectStopsNamingTheCheck) {
  const nlohmann::json j = {{"trials", 50}};
  EXPECT_EQ(j["trials"], 50);  // a present key reads as ever
  EXPECT_DEATH((void)j["arms"], "nlohmann::json's precondition 'it != m_value.object->end\\(\\)' failed");
}

}  // namespace
}  // namespace mearm::core
