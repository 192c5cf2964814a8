#pragma once
// One constexpr table per enum: its names in a file or on the command line.
// The table gives the parse, the print and the "expected ..." list of an
// error, so that the three cannot disagree.
//
//   inline constexpr EnumName<Mode> kModeNames[] = {{Mode::kLockstep, "lockstep"}, {Mode::kRealtime, "realtime"}};
//   enum_parse(kModeNames, "realtime")  -> Mode::kRealtime
//   enum_name(kModeNames, Mode::kLockstep) -> "lockstep"
//   enum_expected(kModeNames) -> "expected lockstep or realtime"
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hilbench {

template <class E>
struct EnumName {
    E value;
    const char* name;
};

template <class E, std::size_t N>
constexpr std::optional<E> enum_parse(const EnumName<E> (&table)[N], std::string_view text) {
    for (const auto& e : table) {
        if (text == e.name) return e.value;
    }
    return std::nullopt;
}

// "?" for a value the table does not list (a table missing an enumerator).
template <class E, std::size_t N>
constexpr const char* enum_name(const EnumName<E> (&table)[N], E value) {
    for (const auto& e : table) {
        if (e.value == value) return e.name;
    }
    return "?";
}

template <class E, std::size_t N>
std::vector<std::string> enum_names(const EnumName<E> (&table)[N]) {
    std::vector<std::string> names;
    for (const auto& e : table) names.emplace_back(e.name);
    return names;
}

// "expected a, b or c", in the table's order.
template <class E, std::size_t N>
std::string enum_expected(const EnumName<E> (&table)[N]) {
    std::string s = "expected ";
    for (std::size_t i = 0; i < N; ++i) {
        if (i > 0) s += i + 1 == N ? " or " : ", ";
        s += table[i].name;
    }
    return s;
}

}  // namespace hilbench
