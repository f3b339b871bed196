// The field tables of a trial's conditions and measures: unique names with the unit last,
// complete finger groups, and every field writes back what it reads.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "gripsim/physics/trial_fields.hpp"

using gripsim::CellValue;
using namespace gripsim::physics;

namespace {

TrialResult filledResult() {
  TrialResult r;
  r.status = TrialStatus::Unstable;
  r.success = true;
  r.failure_reason = "dropped during lift";
  r.slip_time_s = 0.25;
  r.drop_time_s = -1;
  r.com_displacement_grasp_mm = 1.5;
  r.com_displacement_transport_mm = 2.5;
  r.rotation_out_of_plane_deg = 3.5;
  r.finger_slide_mm = {0.1, 0.2, NAN};
  r.contact_force_n = {10, 11, 12};
  r.contact_error_mm = {1, 2, 3};
  r.applied_palm_offset_mm = 4.5;
  r.applied_yaw_offset_deg = 5.5;
  r.steps = 1234;
  r.simulated_s = 2.468;
  r.unstable_reason = "non-finite state at step 7";
  return r;
}

template <class Record>
void expectUniqueNamesWithUnitLast(const std::vector<Field<Record>>& fields) {
  std::set<std::string> names;
  for (const auto& f : fields) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    if (!f.unit.empty()) {
      std::string suffix = "_" + f.unit;
      for (auto& ch : suffix) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      EXPECT_EQ(f.name.substr(f.name.size() - suffix.size()), suffix) << f.name;
    }
  }
}

}  // namespace

TEST(TrialFields, NamesAreUniqueAndEndInTheirUnit) {
  expectUniqueNamesWithUnitLast(conditionColumns());
  expectUniqueNamesWithUnitLast(resultFields());
}

TEST(TrialFields, EveryResultFieldWritesBackWhatItReads) {
  const TrialResult filled = filledResult();
  TrialResult copy;
  for (const auto& f : resultFields()) f.set(copy, f.get(filled));
  for (const auto& f : resultFields()) {
    const CellValue a = f.get(filled), b = f.get(copy);
    if (const auto* x = std::get_if<double>(&a); x && std::isnan(*x)) EXPECT_TRUE(std::isnan(std::get<double>(b))) << f.name;
    else EXPECT_EQ(a, b) << f.name;
  }
  EXPECT_EQ(copy.status, TrialStatus::Unstable);
  EXPECT_EQ(copy.steps, 1234);
  EXPECT_EQ(copy.contact_force_n[2], 12);
}

TEST(TrialFields, FingerGroupsHaveThreeFingersInOrder) {
  std::map<std::string, std::vector<int>> groups;
  for (const auto& f : resultFields())
    if (!f.group.empty()) groups[f.group].push_back(f.finger);
  EXPECT_EQ(groups.size(), 4u);
  for (const auto& [g, fingers] : groups) EXPECT_EQ(fingers, (std::vector<int>{0, 1, 2})) << g;
  EXPECT_TRUE(groups.count("finger_slide_mm"));
  EXPECT_TRUE(groups.count("contact_force_n"));
  EXPECT_TRUE(groups.count("contact_error_mm"));
  EXPECT_TRUE(groups.count("pad_force_estimate_n"));
}

TEST(TrialFields, ConditionsRoundTripIncludingTheWholeSeedRange) {
  TrialConditions c;
  c.mu = 1.25;
  c.weight = 2;
  c.pos_error_mm = 3;
  c.yaw_error_deg = 4;
  c.seed = 0xffffffffffffffffULL;
  TrialConditions copy;
  for (const auto& f : conditionColumns()) f.set(copy, f.get(c));
  EXPECT_EQ(copy.mu, 1.25);
  EXPECT_EQ(copy.weight, 2);
  EXPECT_EQ(copy.pos_error_mm, 3);
  EXPECT_EQ(copy.yaw_error_deg, 4);
  EXPECT_EQ(copy.seed, c.seed);
}

TEST(TrialFields, StatusTextParsesBack) {
  for (TrialStatus s : {TrialStatus::Success, TrialStatus::Failure, TrialStatus::Unstable}) {
    TrialStatus back = TrialStatus::Failure;
    EXPECT_TRUE(parseStatus(statusName(s), &back));
    EXPECT_EQ(back, s);
  }
  TrialStatus untouched = TrialStatus::Success;
  EXPECT_FALSE(parseStatus("error", &untouched));
  EXPECT_EQ(untouched, TrialStatus::Success);
}

// The condition table: one row per condition, each a number with its help and its default inside
// its range, and the one range check refusing each end as the commands report it.
TEST(TrialFields, ConditionTableIsTheOneRangeCheck) {
  const auto& table = conditionFields();
  ASSERT_EQ(table.size(), 4u);
  const TrialConditions defaults;
  for (const auto& f : table) {
    EXPECT_EQ(f.type, FieldType::Real) << f.name;
    ASSERT_TRUE(f.range) << f.name;
    EXPECT_FALSE(f.help.empty()) << f.name;
    EXPECT_TRUE(f.range->contains(std::get<double>(f.get(defaults)))) << f.name;
  }
  // The store's columns are the table's rows, then the seed.
  const auto& columns = conditionColumns();
  ASSERT_EQ(columns.size(), table.size() + 1);
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(columns[i].name, table[i].name);
  EXPECT_EQ(columns.back().name, "seed");

  EXPECT_TRUE(conditionsProblem(defaults).empty());
  const auto problem = [](double TrialConditions::*m, double v) {
    TrialConditions c;
    c.*m = v;
    return conditionsProblem(c).text();
  };
  EXPECT_EQ(problem(&TrialConditions::mu, 0), "mu must be in (0, 10), got 0");
  EXPECT_EQ(problem(&TrialConditions::mu, 10), "mu must be in (0, 10), got 10");
  EXPECT_EQ(problem(&TrialConditions::weight, 101), "weight must be in (0, 100], got 101");
  EXPECT_EQ(problem(&TrialConditions::pos_error_mm, -1), "pos_error_mm must be in [0, 100] mm, got -1");
  EXPECT_EQ(problem(&TrialConditions::yaw_error_deg, 91), "yaw_error_deg must be in [0, 90] deg, got 91");
  EXPECT_EQ(problem(&TrialConditions::mu, std::nan("")), "mu must be in (0, 10), got nan");
}
