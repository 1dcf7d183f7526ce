// The field lists of core/fields.hpp: ranges, text values, validation and
// the entries every front end is generated from.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav {
namespace {

enum class Colour { kRed, kBlue };
inline constexpr std::array<Choice<Colour>, 2> kColourNames{
    {{"red", Colour::kRed}, {"blue", Colour::kBlue}}};

struct Example {
  double length{1.5};
  int count{3};
  std::size_t nodes{10};
  bool on{true};
  Colour colour{Colour::kBlue};

  static constexpr std::string_view kSection = "example";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("length", p.length, "m", open_closed(0, 20), "a length");
    v.number("count", p.count, "-", closed(1, 5), "a count");
    v.number("nodes", p.nodes, "-", at_least(2), "a size");
    v.boolean("on", p.on, "a flag");
    v.choice("colour", p.colour, kColourNames, "a choice");
  }
};

TEST(Range, ContainsItsInteriorAndOnlyTheClosedEnds) {
  EXPECT_TRUE(open_closed(0, 20).contains(20));
  EXPECT_FALSE(open_closed(0, 20).contains(0));
  EXPECT_TRUE(closed_open(0, 1).contains(0));
  EXPECT_FALSE(closed_open(0, 1).contains(1));
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(positive().contains(inf));  // an open infinite end excludes infinity
  EXPECT_TRUE(positive_or_inf().contains(inf));
  EXPECT_TRUE(any_number().contains(-inf));
  for (const Range& r : {positive(), non_negative(), closed(0, 1), any_number()})
    EXPECT_FALSE(r.contains(nan));
  // Seeded property: contains() is the definition, end by end.
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double lo = rng.uniform(-5, 5);
    const double hi = lo + rng.uniform(0, 5);
    const bool lo_open = rng.uniform(0, 1) < 0.5;
    const bool hi_open = rng.uniform(0, 1) < 0.5;
    const Range r{lo, hi, lo_open, hi_open};
    for (const double v : {lo, hi, rng.uniform(-10, 10)}) {
      const bool expected = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
      EXPECT_EQ(r.contains(v), expected) << r.text() << " " << v;
    }
  }
}

TEST(Range, PrintsAsTheDocsReadIt) {
  EXPECT_EQ(open_closed(0, 20).text(), "(0, 20]");
  EXPECT_EQ(closed_open(0, 1).text(), "[0, 1)");
  EXPECT_EQ(positive().text(), "> 0");
  EXPECT_EQ(at_least(2).text(), ">= 2");
  EXPECT_EQ(positive_or_inf().text(), "(0, inf]");
  EXPECT_EQ(open_closed(kPi / 2, kPi).text(), "(pi/2, pi]");
  EXPECT_EQ(positive().requirement(), "finite and > 0");
  EXPECT_EQ(closed(0, 1).requirement(), "in [0, 1]");
  EXPECT_EQ(range_error("planner", "kappa", -1, open_closed(0, 20)),
            "planner.kappa = -1 is invalid: must be in (0, 20]");
}

TEST(FieldValues, ParseTheirTextAndNameWhatIsNot) {
  EXPECT_EQ(parse_field_value<double>("2.5"), 2.5);
  EXPECT_EQ(parse_field_value<double>("+1e-3"), 1e-3);
  EXPECT_EQ(parse_field_value<double>(".inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(parse_field_value<int>("-4"), -4);
  EXPECT_EQ(parse_field_value<std::size_t>("12"), 12u);
  EXPECT_TRUE(parse_field_value<bool>("yes"));
  EXPECT_FALSE(parse_field_value<bool>("off"));
  EXPECT_THROW((void)parse_field_value<double>("nan"), FieldValueError);
  EXPECT_THROW((void)parse_field_value<double>("1.5m"), FieldValueError);
  EXPECT_THROW((void)parse_field_value<int>("1.5"), FieldValueError);
  EXPECT_THROW((void)parse_field_value<std::size_t>("-1"), FieldValueError);
  EXPECT_THROW((void)parse_field_value<bool>("1"), FieldValueError);
  // Every double's text reads back as the same double (shortest round trip).
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const double v = rng.uniform(-1e6, 1e6) * std::pow(10.0, rng.uniform(-12, 12));
    EXPECT_EQ(parse_field_value<double>(field_value_text(v)), v);
  }
}

TEST(FieldEntries, SetGetAndKeepTheDefaultsOfADefaultStruct) {
  Example e;
  e.length = 4.0;  // not the default: the docs still print the default
  std::vector<FieldEntry> entries = field_entries(e);
  ASSERT_EQ(entries.size(), field_count<Example>());
  ASSERT_EQ(entries.size(), 5u);
  EXPECT_EQ(entries[0].key, "length");
  EXPECT_EQ(entries[0].default_text, "1.5");
  EXPECT_EQ(entries[0].get(), "4");
  EXPECT_EQ(entries[0].range, "(0, 20]");
  entries[0].set("2.25");
  EXPECT_EQ(e.length, 2.25);
  entries[2].set("7");
  EXPECT_EQ(e.nodes, 7u);
  entries[3].set("false");
  EXPECT_FALSE(e.on);
  EXPECT_EQ(entries[4].range, "red or blue");
  EXPECT_EQ(entries[4].default_text, "blue");
  entries[4].set("red");
  EXPECT_EQ(e.colour, Colour::kRed);
  EXPECT_EQ(entries[4].get(), "red");
  try {
    entries[4].set("green");
    FAIL() << "green is no colour";
  } catch (const FieldValueError& error) {
    EXPECT_STREQ(error.what(), "'green' is not red or blue");
  }
}

TEST(ValidateFields, NamesTheFirstFieldOutOfItsRange) {
  Example e;
  EXPECT_FALSE(validate_fields(e));
  e.count = 9;
  e.nodes = 1;
  EXPECT_EQ(*validate_fields(e), "example.count = 9 is invalid: must be in [1, 5]");
  e.count = 1;
  EXPECT_EQ(*validate_fields(e), "example.nodes = 1 is invalid: must be finite and >= 2");
  e.nodes = 2;
  e.length = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(*validate_fields(e), "example.length = nan is invalid: must be in (0, 20]");
}

}  // namespace
}  // namespace clfnav
