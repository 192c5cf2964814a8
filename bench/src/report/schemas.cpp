#include "hilbench/bench/schemas.hpp"

#include <nlohmann/json.hpp>

#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

struct SchemaKind {
    const char* name;
    nlohmann::json (*make)();
};
constexpr SchemaKind kSchemas[] = {{"summary", summary_schema}};

}  // namespace

std::vector<std::string> schema_kinds() {
    std::vector<std::string> names;
    for (const auto& k : kSchemas) names.emplace_back(k.name);
    return names;
}

std::optional<std::string> schema_text(std::string_view kind) {
    for (const auto& k : kSchemas) {
        if (kind == k.name) return k.make().dump(2) + "\n";
    }
    return std::nullopt;
}

}  // namespace hilbench::bench
