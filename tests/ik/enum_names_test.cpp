// Each enum's one table of names reads back to its value (issue 19: the CLI, the settings JSON and
// the GUI's saved settings each parsed these names by hand).
#include "reachlab/ik/enum_names.h"

#include <gtest/gtest.h>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/body_model.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {
namespace {

TEST(EnumNames, EveryNameReadsBackToItsValue) {
  for (PikHierarchy h : {PikHierarchy::Paper, PikHierarchy::ReachLab}) {
    EXPECT_EQ(enumNamed<PikHierarchy>(hierarchyName(h), kPikHierarchyNames), h);
  }
  for (BodyLayout l : {BodyLayout::VirtualFoot, BodyLayout::Pelvis}) {
    EXPECT_EQ(enumNamed<BodyLayout>(layoutName(l), kBodyLayoutNames), l);
  }
  for (AnalyticTrunkModel m : {AnalyticTrunkModel::Paper, AnalyticTrunkModel::Balanced}) {
    EXPECT_EQ(enumNamed<AnalyticTrunkModel>(enumName(m, kAnalyticTrunkModelNames), kAnalyticTrunkModelNames),
              m);
  }
  EXPECT_EQ(hierarchyName(PikHierarchy::ReachLab), "reachlab");
  EXPECT_EQ(layoutName(BodyLayout::Pelvis), "pelvis");
}

TEST(EnumNames, AnUnknownNameIsNone) {
  EXPECT_FALSE(enumNamed<BodyLayout>("Pelvis", kBodyLayoutNames).has_value());  // names are exact
  EXPECT_FALSE(enumNamed<PikHierarchy>("", kPikHierarchyNames).has_value());
}

}  // namespace
}  // namespace reachlab::ik
