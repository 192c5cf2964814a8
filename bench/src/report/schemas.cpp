#include "hilbench/bench/schemas.hpp"

#include <nlohmann/json.hpp>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/sweep_file.hpp"
#include "hilbench/config/key_table.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "report/channels.hpp"
#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

using nlohmann::json;
using config::ValueKind;

json number_schema(const config::Key& k, bool integer) {
    json n = {{"type", integer ? "integer" : "number"}, {"minimum", k.min}, {"maximum", k.max}};
    return n;
}

json words_schema(const config::Key& k) {
    json e = json::array();
    for (const auto& w : k.words()) e.push_back(w);
    return {{"enum", e}};
}

json mapping_schema(const config::KeyTable& t);

// One key's value, as the loader reads it.
json value_schema(const config::Key& k) {
    switch (k.kind) {
        case ValueKind::kNumber: return number_schema(k, false);
        case ValueKind::kInteger: return number_schema(k, true);
        case ValueKind::kString: return {{"type", "string"}};
        case ValueKind::kText: return {{"type", {"string", "array", "object"}}};
        case ValueKind::kStrings: return {{"type", "array"}, {"items", {{"type", "string"}}}, {"minItems", 1}};
        case ValueKind::kNumbers: return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 1}};
        case ValueKind::kBool: return {{"type", "boolean"}};
        case ValueKind::kWord: return words_schema(k);
        case ValueKind::kNumberOrWord:
            return {{"oneOf", json::array({number_schema(k, false), {{"const", k.words().front()}}})}};
        case ValueKind::kFile: return {{"type", "string"}, {"minLength", 1}};
        case ValueKind::kMapping: return mapping_schema(*k.nested);
        case ValueKind::kList: return {{"type", "array"}, {"items", mapping_schema(*k.nested)}};
        case ValueKind::kSteps: {
            const json pair = {{"type", "array"},
                               {"prefixItems", json::array({{{"type", "number"}, {"minimum", 0}}, number_schema(k, false)})},
                               {"minItems", 2},
                               {"maxItems", 2}};
            const json steps = {{"type", "array"}, {"items", pair}};
            if (k.words == nullptr) return steps;
            return {{"oneOf", json::array({steps, {{"const", k.words().front()}}})}};
        }
        case ValueKind::kVec3:
        case ValueKind::kPair: {
            const int n = k.kind == ValueKind::kVec3 ? 3 : 2;
            return {{"type", "array"}, {"items", number_schema(k, false)}, {"minItems", n}, {"maxItems", n}};
        }
    }
    return json::object();
}

json mapping_schema(const config::KeyTable& t) {
    json s = {{"type", "object"}, {"properties", json::object()}, {"additionalProperties", false}};
    json required = json::array();
    for (const config::Key& k : t) {
        json v = value_schema(k);
        std::string d = k.meaning;
        if (*k.unit != '\0') d += (d.empty() ? "[" : " [") + std::string(k.unit) + "]";
        v["description"] = d;
        if (!k.required && k.has_default && (k.kind == ValueKind::kNumber || k.kind == ValueKind::kInteger)) {
            v["default"] = k.default_value;
        }
        s["properties"][k.name] = v;
        if (k.required) required.push_back(k.name);
    }
    if (!required.empty()) s["required"] = required;
    return s;
}

json file_schema(const config::KeyTable& t, const char* title, const char* description) {
    json s = mapping_schema(t);
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = title;
    s["description"] = description;
    return s;
}

json vehicle_schema() {
    return file_schema(plant::vehicle_keys(), "hilbench vehicle file",
                       "The plant's parameters, SI (docs/plant_model.md); generated from the vehicle loader's field "
                       "table. The loader checks more: a physical inertia tensor, esc_cmd_min < esc_cmd_max, "
                       "sensor-path keys only with imu_rate_hz > 0, filter cutoffs below the IMU's Nyquist frequency.");
}

json gains_schema() {
    json s = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"title", "hilbench gains file"},
              {"description",
               "The controller's gains and its own vehicle model (controller_under_test/gains/, docs/controller.md); "
               "generated from the gains loader's key tables, one per controller kind. The loader checks more: "
               "esc_min < esc_max."},
              {"oneOf", json::array({mapping_schema(node::gains_keys(node::ControllerKind::kSmcDobPid)),
                                     mapping_schema(node::gains_keys(node::ControllerKind::kCascadePid))})}};
    return s;
}

json sweep_schema() {
    return file_schema(sweep_keys(), "hilbench sweep file",
                       "A base scenario over a parameter grid and/or Monte Carlo seeds (scenarios/README.md, Sweeps); "
                       "generated from the sweep loader's key tables. The loader checks more: that the base scenario "
                       "is valid, that every target names a number in it or its gains file, the grid's size, and "
                       "every run the sweep generates.");
}

json scenario_schema() {
    return file_schema(scenario_keys(), "hilbench scenario file",
                       "A scenario: vehicle, controller, references, disturbances, faults and checks (scenarios/README.md); "
                       "generated from the scenario loader's key tables. The loader checks more than the schema can say "
                       "(files exist, a key given twice, times that increase, keys that a kind needs).");
}

struct SchemaKind {
    const char* name;
    nlohmann::json (*make)();
};
constexpr SchemaKind kSchemas[] = {
    {"summary", summary_schema}, {"scenario", scenario_schema}, {"vehicle", vehicle_schema}, {"gains", gains_schema},
    {"sweep", sweep_schema}};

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

std::string telemetry_channels(bool markdown) {
    if (markdown) return telemetry::channels_markdown();
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < telemetry::kChannels; ++i) {
        const telemetry::ChannelDef& c = telemetry::channel(i);
        out.push_back({{"id", i + 1},
                       {"topic", c.topic},
                       {"schema_name", c.schema_name},
                       {"description", c.description},
                       {"schema", nlohmann::json::parse(telemetry::json_schema(c))}});
    }
    return out.dump(2) + "\n";
}

}  // namespace hilbench::bench
