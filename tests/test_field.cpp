// The field mechanism (field.hpp): ranges, the member builders, lookup and lists of names.
#include "gripsim/physics/field.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

using namespace gripsim::physics;
using gripsim::CellValue;

namespace {

enum class Colour { Red, Blue };
const char* colourName(Colour c) { return c == Colour::Red ? "red" : "blue"; }
bool parseColour(const std::string& t, Colour* c) {
  if (t != "red" && t != "blue") return false;
  *c = t == "red" ? Colour::Red : Colour::Blue;
  return true;
}

struct Record {
  double length_mm = 1.5;
  int count = 3;
  bool on = true;
  std::string note = "n";
  Colour colour = Colour::Red;
};

}  // namespace

TEST(ValueRange, ContainsAndText) {
  EXPECT_EQ(ValueRange::leftOpen(0, 0.01).text(), "(0, 0.01]");
  EXPECT_EQ(ValueRange::closed(1, 1000).text(), "[1, 1000]");
  EXPECT_EQ(ValueRange::positive().text(), "(0, inf)");
  EXPECT_FALSE(ValueRange::leftOpen(0, 1).contains(0));
  EXPECT_TRUE(ValueRange::leftOpen(0, 1).contains(1));
  EXPECT_TRUE(ValueRange::closed(0, 1).contains(0));
  EXPECT_FALSE(ValueRange::closed(0, 1).contains(1.0000001));
  EXPECT_TRUE(ValueRange::positive().contains(1e300));
  EXPECT_FALSE(ValueRange::positive().contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(ValueRange::closed(0, 1).contains(std::numeric_limits<double>::quiet_NaN()));
}

TEST(ValueRange, OpenExcludesBothEnds) {
  EXPECT_EQ(ValueRange::open(0, 10).text(), "(0, 10)");
  EXPECT_FALSE(ValueRange::open(0, 10).contains(0));
  EXPECT_FALSE(ValueRange::open(0, 10).contains(10));
  EXPECT_TRUE(ValueRange::open(0, 10).contains(9.999));
}

// Each builder reads and writes its own member, with the cell type of its FieldType.
TEST(Field, EachBuilderReadsAndWritesItsMember) {
  const auto length = realField<Record>("length_mm", "mm", &Record::length_mm, "length", 1);
  const auto count = integerField<Record>("count", &Record::count);
  const auto on = booleanField<Record>("on", &Record::on);
  const auto note = textField<Record>("note", &Record::note);
  const auto colour = enumField<Record, Colour>("colour", &Record::colour, colourName, parseColour);
  Record r;
  EXPECT_EQ(length.type, FieldType::Real);
  EXPECT_EQ(std::get<double>(length.get(r)), 1.5);
  EXPECT_EQ(std::get<long long>(count.get(r)), 3);
  EXPECT_EQ(std::get<long long>(on.get(r)), 1);
  EXPECT_EQ(std::get<std::string>(colour.get(r)), "red");
  length.set(r, 2.5);
  count.set(r, 7LL);
  on.set(r, 0LL);
  note.set(r, std::string("m"));
  colour.set(r, std::string("blue"));
  EXPECT_EQ(r.length_mm, 2.5);
  EXPECT_EQ(r.count, 7);
  EXPECT_FALSE(r.on);
  EXPECT_EQ(r.note, "m");
  EXPECT_EQ(r.colour, Colour::Blue);
  colour.set(r, std::string("green"));  // refused by its parse: the member stays
  EXPECT_EQ(r.colour, Colour::Blue);
  EXPECT_EQ(numberOf(length, r), 2.5);
  EXPECT_EQ(numberOf(count, r), 7.0);
}

TEST(Field, FindFieldByName) {
  const std::vector<Field<Record>> fields = {realField<Record>("length_mm", "mm", &Record::length_mm),
                                             integerField<Record>("count", &Record::count)};
  EXPECT_EQ(findField(fields, "count"), &fields[1]);
  EXPECT_EQ(findField(fields, "length"), nullptr);
}

TEST(Field, OrListJoinsNames) {
  EXPECT_EQ(orList({}), "");
  EXPECT_EQ(orList({"a"}), "a");
  EXPECT_EQ(orList({"a", "b"}), "a or b");
  EXPECT_EQ(orList({"a", "b", "c"}), "a, b or c");
}
