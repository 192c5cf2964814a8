#pragma once
// The keys of one mapping of an input file, as a table: each key's kind,
// unit, range, default and meaning. A loader reads its mapping through the
// table (the allowed keys, each number's spec), and the file's published
// JSON Schema is generated from the same tables, so the two cannot differ.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hilbench/config/config_error.hpp"

namespace YAML {
class Node;
}

namespace hilbench::config {

enum class ValueKind : unsigned char {
    kNumber,        // a finite number in [min, max]
    kInteger,       // an integer in [min, max]
    kString,        // text
    kBool,          // true or false
    kWord,          // one of words()
    kNumberOrWord,  // a number in [min, max], or the one word of words()
    kFile,          // a path to an existing file, relative to the file that names it
    kMapping,       // a mapping with the keys of `nested`
    kList,          // a list of mappings with the keys of `nested`
    kSteps,         // a list of [time_s, value] pairs, the values in [min, max]
    kVec3,          // a list of 3 numbers in [min, max]
    kPair,          // a list of 2 numbers in [min, max]
    kText,          // free text: a string, a list or a mapping of them
    kStrings,       // a non-empty list of strings
    kNumbers,       // a non-empty list of finite numbers
};

struct KeyTable;

struct Key {
    const char* name;
    ValueKind kind;
    const char* unit = "";
    double min = 0, max = 0;
    bool required = false;
    double default_value = 0;
    const char* meaning = "";
    std::vector<std::string> (*words)() = nullptr;  // kWord, kNumberOrWord
    const KeyTable* nested = nullptr;               // kMapping, kList
    bool has_default = true;  // false: the default depends on where the mapping is (the meaning says)
};

struct KeyTable {
    const char* what;  // "the scenario", "a disturbance": for messages
    const Key* keys;
    std::size_t size;
    [[nodiscard]] const Key* begin() const { return keys; }
    [[nodiscard]] const Key* end() const { return keys + size; }
};

template <std::size_t N>
constexpr KeyTable key_table(const char* what, const Key (&keys)[N]) {
    return KeyTable{what, keys, N};
}

// The key's entry; a name the table does not have is a programming error
// (it aborts with the name, in every build).
const Key& key_of(const KeyTable& t, std::string_view name);

// The number spec of a kNumber, kInteger or kNumberOrWord key.
NumberSpec number_spec(const KeyTable& t, std::string_view name);

// Refuses a key the table does not list (file:line:column, the allowed keys).
void reject_unknown_keys(const YAML::Node& map, const KeyTable& t, const std::string& file);

}  // namespace hilbench::config
