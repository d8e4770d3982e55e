// Tests of solver/steady/SteadyStatus: the names written to outputs and read back.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/Error.hpp"
#include "solver/steady/SteadyStatus.hpp"

using granlc::solver::SteadyStatus;

TEST(SteadyStatus, NamesRoundTrip) {
  const std::pair<SteadyStatus, const char*> all[] = {
      {SteadyStatus::Steady, "steady"},           {SteadyStatus::StrainReached, "strain-reached"},
      {SteadyStatus::Tumbling, "tumbling"},       {SteadyStatus::Wagging, "wagging"},
      {SteadyStatus::NotConverged, "not-converged"}, {SteadyStatus::UnderResolved, "under-resolved"}};
  for (const auto& [status, name] : all) {
    EXPECT_EQ(toString(status), name);
    EXPECT_EQ(granlc::solver::steadyStatusFromString(name), status);
    std::ostringstream os;
    os << status;
    EXPECT_EQ(os.str(), name);
  }
}

TEST(SteadyStatus, UnknownNameIsAnInputError) {
  EXPECT_THROW(granlc::solver::steadyStatusFromString("converged"), granlc::InputError);
  EXPECT_THROW(granlc::solver::steadyStatusFromString(""), granlc::InputError);
}
