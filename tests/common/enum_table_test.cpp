// One table per enum: parse and print are inverse over every entry, and the
// "expected ..." list names every entry in order.
#include <gtest/gtest.h>

#include "hilbench/common/enum_table.hpp"

using namespace hilbench;

namespace {

enum class Colour { kRed, kGreen, kBlue, kUnlisted };
constexpr EnumName<Colour> kColourNames[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};
constexpr EnumName<bool> kOne[] = {{true, "yes"}};
constexpr EnumName<bool> kTwo[] = {{true, "pass"}, {false, "fail"}};

}  // namespace

TEST(EnumTable, ParseAndPrintAreInverse) {
    for (const auto& e : kColourNames) {
        EXPECT_EQ(enum_parse(kColourNames, enum_name(kColourNames, e.value)), e.value) << e.name;
    }
    static_assert(enum_parse(kColourNames, "green") == Colour::kGreen, "usable at compile time");
}

TEST(EnumTable, UnknownTextAndUnlistedValuesAreSaidToBeSo) {
    EXPECT_FALSE(enum_parse(kColourNames, "Red").has_value()) << "names are exact";
    EXPECT_FALSE(enum_parse(kColourNames, "").has_value());
    EXPECT_STREQ(enum_name(kColourNames, Colour::kUnlisted), "?");
}

TEST(EnumTable, TheExpectedListNamesEveryEntryInOrder) {
    EXPECT_EQ(enum_expected(kColourNames), "expected red, green or blue");
    EXPECT_EQ(enum_expected(kTwo), "expected pass or fail");
    EXPECT_EQ(enum_expected(kOne), "expected yes");
    EXPECT_EQ(enum_names(kColourNames), (std::vector<std::string>{"red", "green", "blue"}));
}
