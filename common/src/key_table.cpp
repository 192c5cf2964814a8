#include "hilbench/config/key_table.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace hilbench::config {

const Key& key_of(const KeyTable& t, std::string_view name) {
    for (const Key& k : t) {
        if (name == k.name) return k;
    }
    std::fprintf(stderr, "hilbench: internal error: no key '%.*s' in the table of %s\n", static_cast<int>(name.size()),
                 name.data(), t.what);
    std::abort();
}

NumberSpec number_spec(const KeyTable& t, std::string_view name) {
    const Key& k = key_of(t, name);
    if (k.kind != ValueKind::kNumber && k.kind != ValueKind::kInteger && k.kind != ValueKind::kNumberOrWord) {
        std::fprintf(stderr, "hilbench: internal error: key '%s' of %s is not a number\n", k.name, t.what);
        std::abort();
    }
    return NumberSpec{k.name, k.unit, k.min, k.max, k.required, k.default_value};
}

void reject_unknown_keys(const YAML::Node& map, const KeyTable& t, const std::string& file) {
    std::vector<const char*> names;
    names.reserve(t.size + 1);
    for (const Key& k : t) names.push_back(k.name);
    names.push_back(nullptr);
    reject_unknown_keys(map, names.data(), file, t.what);
}

}  // namespace hilbench::config
