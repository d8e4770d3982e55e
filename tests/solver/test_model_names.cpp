// Tests of solver/model/ModelNames: the choice lists every continuum command accepts, and
// the kernel "auto" resolved by shape.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/Error.hpp"
#include "solver/model/ModelNames.hpp"

using granlc::solver::choices;
using granlc::solver::KernelKind;

TEST(ModelNames, ChoiceListsInCommandOrder) {
  using V = std::vector<std::string>;
  EXPECT_EQ(choices(granlc::solver::shapeNames()), (V{"spheroid", "rod"}));
  EXPECT_EQ(choices(granlc::solver::kernelNames()),
            (V{"auto", "none", "spheroid-bp", "rod-onsager", "gaussian-overlap"}));
  EXPECT_EQ(choices(granlc::solver::diffusivityNames()), (V{"tube", "constant"}));
  EXPECT_EQ(choices(granlc::solver::driveNames()), (V{"screened-jeffery", "jeffery", "empirical", "none"}));
  for (const auto* list : {&granlc::solver::shapeNames(), &granlc::solver::kernelNames(),
                           &granlc::solver::diffusivityNames(), &granlc::solver::driveNames()})
    for (const auto& n : *list) EXPECT_FALSE(n.description.empty()) << n.name;
}

TEST(ModelNames, EveryKernelNameButAutoIsAKernelKind) {
  for (const auto& n : granlc::solver::kernelNames()) {
    if (n.name == granlc::solver::names::kAuto) continue;
    EXPECT_EQ(granlc::solver::kernelKindName(granlc::solver::parseKernelKind(std::string(n.name))), n.name);
  }
}

TEST(ModelNames, AutoKernelByShape) {
  EXPECT_EQ(granlc::solver::resolveKernel("auto", "rod"), KernelKind::RodOnsager);
  EXPECT_EQ(granlc::solver::resolveKernel("auto", "spheroid"), KernelKind::SpheroidBernePechukas);
  EXPECT_EQ(granlc::solver::resolveKernel("none", "rod"), KernelKind::None);
  EXPECT_THROW(granlc::solver::resolveKernel("onsager", "rod"), granlc::ParameterError);
}
