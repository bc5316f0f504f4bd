// The console's tables (console/parameter_tables.h): every row's default inside its range, names
// unique over the four tables the agent serves, group keys unique inside a profile file, and each
// table's profile round trip through the same bound rows the window's forms take.
#include <gtest/gtest.h>

#include <set>

#include "common/param_profile.h"
#include "console/parameter_tables.h"
#include "vision/pipeline_profile.h"

using namespace waymark;

namespace {

TEST(ParameterTables, NamesAreUniqueOverTheAgentsTablesAndDefaultsLieInRange) {
  vision::QrPipelineParams pipeline;
  console::MissionRunner::Tuning mission;
  console::LocNavTuning locnav;
  std::vector<ParamRow> rows = vision::pipelineParamTable().bind(pipeline);
  for (auto& r : console::missionTable().bind(mission)) rows.push_back(std::move(r));
  for (auto& r : console::locNavRows(locnav)) rows.push_back(std::move(r));
  std::set<std::string> names, tables, groups_per_file;
  for (const ParamRow& r : rows) {
    EXPECT_TRUE(names.insert(r.table + "." + r.key()).second) << r.key();
    // A profile file holds a form's groups by key: the localization form's file holds two tables.
    EXPECT_TRUE(groups_per_file.insert(r.key()).second) << r.key();
    tables.insert(r.table);
    EXPECT_GE(r.get(), r.info.min) << r.key();
    EXPECT_LE(r.get(), r.info.max) << r.key();
    EXPECT_FALSE(r.info.doc.empty()) << r.key();
  }
  EXPECT_EQ(tables, (std::set<std::string>{"pipeline", "mission", "localization", "navigation"}));
}

// Every row of `far` set to its maximum, saved, and loaded through `back`.
void roundTrip(const std::vector<ParamRow>& far, const std::vector<ParamRow>& back,
               const std::string& file) {
  for (const ParamRow& r : far) r.set(clampToSpec(r.info, r.info.max));
  const std::string path = testing::TempDir() + "/" + file;
  ASSERT_TRUE(saveParamProfile(path, far));
  const Status st = loadParamProfile(path, back);
  ASSERT_TRUE(st) << st.text();
  for (size_t i = 0; i < far.size(); ++i)
    EXPECT_DOUBLE_EQ(back[i].get(), far[i].get()) << far[i].key();
}

TEST(ParameterTables, TheMissionsAndLocalizationsProfilesRoundTrip) {
  console::MissionRunner::Tuning m, m_back;
  roundTrip(console::missionTable().bind(m), console::missionTable().bind(m_back),
            "mission.profile.yaml");
  EXPECT_EQ(m_back.mission.servo.max_speed_mps, m.mission.servo.max_speed_mps);
  console::LocNavTuning l, l_back;
  roundTrip(console::locNavRows(l), console::locNavRows(l_back), "locnav.profile.json");
  EXPECT_EQ(l_back.nav.dwa.max_vel_mps, l.nav.dwa.max_vel_mps);
}

TEST(ParameterTables, AProfileOfAnotherTableIsRefusedByName) {
  vision::QrPipelineParams p;
  const std::string path = testing::TempDir() + "/pipeline.profile.yaml";
  ASSERT_TRUE(vision::saveProfile(path, p));
  console::MissionRunner::Tuning m;
  const Status st = loadParamProfile(path, console::missionTable().bind(m));
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), path +
                           ":4:3: binarize: no such group here (this profile's groups are marker, "
                           "servo, mission): a profile of another panel?");
}

TEST(ParameterTables, AValueOffItsRowsStepComesBackAsItWasSaved) {
  // A start-up value (the world's camera gives the servo 430.08 px) on a row stepped by 1.
  console::MissionRunner::Tuning m, back;
  m.mission.servo.expected_size_px = 430.08;
  const std::string path = testing::TempDir() + "/offstep.profile.yaml";
  ASSERT_TRUE(saveParamProfile(path, console::missionTable().bind(m)));
  const Status st = loadParamProfile(path, console::missionTable().bind(back));
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(back.mission.servo.expected_size_px, 430.08);
}

}  // namespace
