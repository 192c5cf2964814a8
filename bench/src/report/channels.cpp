#include "report/channels.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "report/exact_format.hpp"

namespace hilbench::bench::telemetry {

namespace {

constexpr const char* kTime = "simulated time of the sample, s (signals.csv t_s)";

constexpr Field kAttitudeFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"roll_ref_deg", Kind::kNumber, "roll reference, deg"},
    {"roll_deg", Kind::kNumber, "roll angle, deg"},
    {"pitch_ref_deg", Kind::kNumber, "pitch reference, deg"},
    {"pitch_deg", Kind::kNumber, "pitch angle, deg"},
    {"yaw_rate_ref_dps", Kind::kNumber, "yaw-rate reference, deg/s"},
    {"yaw_rate_dps", Kind::kNumber, "yaw rate (body r), deg/s"},
    {"yaw_deg", Kind::kNumber, "yaw angle, deg"},
};
constexpr Field kRatesFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"p_dps", Kind::kNumber, "body roll rate p, deg/s"},
    {"q_dps", Kind::kNumber, "body pitch rate q, deg/s"},
    {"r_dps", Kind::kNumber, "body yaw rate r, deg/s"},
    {"roll_rate_ref_dps", Kind::kNumber, "roll-rate reference p* (control: rate), deg/s"},
    {"pitch_rate_ref_dps", Kind::kNumber, "pitch-rate reference q* (control: rate), deg/s"},
    {"yaw_rate_ref_dps", Kind::kNumber, "yaw-rate reference, deg/s"},
};
constexpr Field kSensorsFields[] = {
    {"t_s", Kind::kNumber, "simulated time the measurement was taken at, s (the period's start: /attitude's t_s - dt)"},
    {"roll_deg", Kind::kNumber, "roll angle as sent to the controller (sensor path, noise, bias, faults), deg"},
    {"pitch_deg", Kind::kNumber, "pitch angle as sent, deg"},
    {"yaw_deg", Kind::kNumber, "yaw angle as sent, deg"},
    {"p_dps", Kind::kNumber, "body roll rate p as sent, deg/s"},
    {"q_dps", Kind::kNumber, "body pitch rate q as sent, deg/s"},
    {"r_dps", Kind::kNumber, "body yaw rate r as sent, deg/s"},
};
constexpr Field kMotorsFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"esc", Kind::kNumberArray, "motor command per rotor as applied, ESC units 0..1 (signals.csv motorN_esc)"},
};
constexpr Field kRotorsFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"speed_radps", Kind::kNumberArray, "rotor speed per rotor, rad/s (signals.csv rotorN_radps)"},
};
constexpr Field kDisturbanceFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"dist_x_Nm", Kind::kNumber, "injected disturbance torque about body x, N m"},
    {"dist_y_Nm", Kind::kNumber, "injected disturbance torque about body y, N m"},
    {"dist_z_Nm", Kind::kNumber, "injected disturbance torque about body z, N m"},
    {"dhat_x_Nm", Kind::kNumber, "the DOB's estimate about body x (CTRL_DOB), N m"},
    {"dhat_y_Nm", Kind::kNumber, "the DOB's estimate about body y, N m"},
    {"dhat_z_Nm", Kind::kNumber, "the DOB's estimate about body z, N m"},
};
constexpr Field kStatusFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"answered", Kind::kBool, "the controller answered this period in time"},
    {"status_faults", Kind::kInteger, "CTRL_STATUS fault bits (docs/protocol.md)"},
};
constexpr Field kTimingFields[] = {
    {"t_s", Kind::kNumber, kTime},
    {"answer_latency_us", Kind::kNumber, "sensor set sent to the last answer frame back, us; null when unanswered"},
    {"lateness_us", Kind::kNumber, "realtime: how late the period started against its schedule, us; null in lockstep"},
    {"deadline_missed", Kind::kBool,
     "this period counted a deadline miss (lockstep: unanswered; realtime: the bench started it after its end)"},
    {"deadline_misses", Kind::kInteger, "deadline misses so far, periods (summary.json deadline_misses at the end)"},
};
constexpr Field kCanFields[] = {
    {"t_s", Kind::kNumber, "simulated time of the period the frame belongs to, s"},
    {"wall_us", Kind::kInteger, "the frame's timestamp in bus.log, us since the epoch"},
    {"dir", Kind::kString, "tx (the bench sent it) or rx (the bench received it)"},
    {"id", Kind::kInteger, "CAN identifier (for an error frame: its error class bits)"},
    {"extended", Kind::kBool, "29-bit identifier"},
    {"fd", Kind::kBool, "CAN FD frame"},
    {"error_frame", Kind::kBool, "an error frame reported by the controller"},
    {"data", Kind::kString, "payload, hex, as bus.log writes it"},
};
constexpr Field kEventsFields[] = {
    {"t_s", Kind::kNumber, "simulated time of the event, s"},
    {"kind", Kind::kString, "what was injected (the scenario's fault kind; can_ prefix for bus faults)"},
    {"phase", Kind::kString, "start or end"},
    {"detail", Kind::kString, "direction or target, as summary.json's injected_faults"},
};
constexpr Field kChecksFields[] = {
    {"t_s", Kind::kNumber, "simulated time the values are taken at, s"},
    {"checks", Kind::kJson,
     "each check as it stands so far: name, passed, value, limit, unit; value null for a check known only at the "
     "end (bus_load, the DroneCAN checks)"},
};
constexpr Field kVerdictFields[] = {
    {"t_s", Kind::kNumber, "simulated time at the end of the run, s"},
    {"verdict", Kind::kString, "pass, fail or incomplete, as summary.json"},
    {"exit_code", Kind::kInteger, "the run's exit code"},
    {"cause", Kind::kString, "why the run ended early, or empty"},
    {"checks", Kind::kJson, "each check: name, passed, value, limit, unit"},
};

static_assert(kChecksInterval_s == 0.1, "/checks' description names its interval");
#define HILBENCH_FIELDS(a) a, sizeof(a) / sizeof((a)[0])
constexpr ChannelDef kTable[kChannels] = {
    {Channel::kAttitude, "/attitude", "hilbench.Attitude", "roll, pitch, yaw and their references, once a period",
     HILBENCH_FIELDS(kAttitudeFields)},
    {Channel::kRates, "/rates", "hilbench.BodyRates", "body rates and their references, once a period",
     HILBENCH_FIELDS(kRatesFields)},
    {Channel::kSensors, "/sensors", "hilbench.Sensors",
     "the measurement sent to the controller, once a period, in runs whose sensor path, sensor noise, bias, "
     "quantisation or sensor faults make it differ from the plant's state",
     HILBENCH_FIELDS(kSensorsFields)},
    {Channel::kMotors, "/motors", "hilbench.Motors", "the motor commands the plant applied, once a period",
     HILBENCH_FIELDS(kMotorsFields)},
    {Channel::kRotors, "/rotors", "hilbench.Rotors", "rotor speeds, once a period", HILBENCH_FIELDS(kRotorsFields)},
    {Channel::kDisturbance, "/disturbance", "hilbench.Disturbance",
     "the injected disturbance torque and the DOB's estimate, once a period", HILBENCH_FIELDS(kDisturbanceFields)},
    {Channel::kStatus, "/controller_status", "hilbench.ControllerStatus",
     "whether the controller answered, and its status fault bits, once a period", HILBENCH_FIELDS(kStatusFields)},
    {Channel::kTiming, "/timing", "hilbench.Timing", "the bench's own timing, once a period",
     HILBENCH_FIELDS(kTimingFields)},
    {Channel::kCan, "/can", "hilbench.CanFrame", "every frame bus.log holds, in its order", HILBENCH_FIELDS(kCanFields)},
    {Channel::kEvents, "/events", "hilbench.Event", "injected faults as they start and end",
     HILBENCH_FIELDS(kEventsFields)},
    {Channel::kChecks, "/checks", "hilbench.RunningChecks",
     "the checks' running values, every 0.1 s of simulated time", HILBENCH_FIELDS(kChecksFields)},
    {Channel::kVerdict, "/verdict", "hilbench.Verdict", "the checks and the verdict, once at the end",
     HILBENCH_FIELDS(kVerdictFields)},
};
#undef HILBENCH_FIELDS

constexpr bool table_in_order() {
    for (std::size_t i = 0; i < kChannels; ++i) {
        if (static_cast<std::size_t>(kTable[i].id) != i) return false;
    }
    return true;
}
static_assert(table_in_order(), "kTable is indexed by Channel");

constexpr std::size_t kMaxFields = 16;
constexpr bool fields_bounded() {
    for (const ChannelDef& c : kTable) {
        if (c.field_count > kMaxFields) return false;
    }
    return true;
}
static_assert(fields_bounded(), "a channel has more fields than FieldKeys holds");

// A bounded writer into out[0, cap): every put checks the room left.
struct Out {
    char* p;
    char* end;
    bool ok = true;
    void put(std::string_view v) {
        if (!ok || static_cast<std::size_t>(end - p) < v.size()) {
            ok = false;
            return;
        }
        std::memcpy(p, v.data(), v.size());
        p += v.size();
    }
    void number(double v) {
        if (!std::isfinite(v)) return put("null");
        if (!ok || end - p < 32) {
            ok = false;
            return;
        }
        p = format_g9(p, end, v);
    }
    void integer(std::int64_t v) {
        if (!ok || end - p < 24) {
            ok = false;
            return;
        }
        p = std::to_chars(p, end, v).ptr;
    }
    void text(std::string_view v) {
        put("\"");
        // Most text (hex payloads, tx/rx, kinds) needs no escape: one copy.
        const bool plain = std::none_of(v.begin(), v.end(), [](char c) {
            return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20;
        });
        if (plain) {
            put(v);
            put("\"");
            return;
        }
        for (const char c : v) {
            if (c == '"' || c == '\\') {
                const char e[2] = {'\\', c};
                put(std::string_view(e, 2));
            } else if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
                put(buf);
            } else {
                put(std::string_view(&c, 1));
            }
        }
        put("\"");
    }
};

nlohmann::ordered_json field_schema(const Field& f);

// One entry of /verdict's checks: what Recorder::close writes for each
// check and what the verdict schema says of it.
constexpr Field kCheckFields[] = {
    {"name", Kind::kString, "the check's name"},
    {"passed", Kind::kBool, "its own condition held"},
    {"value", Kind::kNumber, "what the run measured"},
    {"limit", Kind::kNumber, "its limit"},
    {"unit", Kind::kString, "the unit of value and limit"},
};
constexpr ChannelDef kCheckEntry{Channel::kVerdict, "", "hilbench.Check", "one check and its outcome",
                                 kCheckFields, sizeof kCheckFields / sizeof kCheckFields[0]};
static_assert(sizeof kCheckFields / sizeof kCheckFields[0] <= kMaxFields);

nlohmann::ordered_json object_schema(const ChannelDef& c) {
    nlohmann::ordered_json props = nlohmann::ordered_json::object();
    nlohmann::ordered_json required = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < c.field_count; ++i) {
        props[c.fields[i].name] = field_schema(c.fields[i]);
        required.push_back(c.fields[i].name);
    }
    return {{"type", "object"}, {"properties", props}, {"required", required}, {"additionalProperties", false}};
}

nlohmann::ordered_json field_schema(const Field& f) {
    const nlohmann::ordered_json number = nlohmann::ordered_json::array({"number", "null"});
    nlohmann::ordered_json s;
    switch (f.kind) {
        case Kind::kNumber: s["type"] = number; break;
        case Kind::kInteger: s["type"] = "integer"; break;
        case Kind::kBool: s["type"] = "boolean"; break;
        case Kind::kString: s["type"] = "string"; break;
        case Kind::kNumberArray: s = {{"type", "array"}, {"items", {{"type", number}}}}; break;
        case Kind::kJson: s = {{"type", "array"}, {"items", object_schema(kCheckEntry)}}; break;
    }
    s["description"] = f.description;
    return s;
}

}  // namespace

const ChannelDef& channel(Channel c) { return kTable[static_cast<std::size_t>(c)]; }
const ChannelDef& channel(std::size_t i) { return kTable[i]; }

std::string json_schema(const ChannelDef& c) {
    nlohmann::ordered_json s = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                                {"title", c.schema_name},
                                {"description", c.description}};
    s.update(object_schema(c));
    return s.dump();
}

const ChannelDef& check_entry() { return kCheckEntry; }

namespace {

// Each field's key as a message spells it, with what precedes it ("{" or
// ","): one copy per field instead of four, worked out once per table.
struct FieldKeys {
    std::string key[kMaxFields];
};
constexpr std::size_t kTableKeys = kChannels + 1;  // the channels, then the check entry
const FieldKeys& keys_of(const ChannelDef& c) {
    static const auto table = [] {
        std::array<FieldKeys, kTableKeys> t;
        for (std::size_t i = 0; i < kTableKeys; ++i) {
            const ChannelDef& d = i < kChannels ? kTable[i] : kCheckEntry;
            for (std::size_t f = 0; f < d.field_count; ++f) {
                t[i].key[f] = std::string(f == 0 ? "{\"" : ",\"") + d.fields[f].name + "\":";
            }
        }
        return t;
    }();
    return table[&c == &kCheckEntry ? kChannels : static_cast<std::size_t>(c.id)];
}

}  // namespace

std::size_t format_message(const ChannelDef& c, const Value* values, char* out, std::size_t cap) {
    Out o{out, out + cap};
    const FieldKeys& keys = keys_of(c);
    for (std::size_t i = 0; i < c.field_count; ++i) {
        const Field& f = c.fields[i];
        const Value& v = values[i];
        o.put(keys.key[i]);
        switch (f.kind) {
            case Kind::kNumber: o.number(v.number); break;
            case Kind::kInteger: o.integer(v.integer); break;
            case Kind::kBool: o.put(v.boolean ? "true" : "false"); break;
            case Kind::kString: o.text(v.text); break;
            case Kind::kJson: o.put(v.text.empty() ? std::string_view("[]") : v.text); break;
            case Kind::kNumberArray:
                o.put("[");
                for (int k = 0; k < v.array_n; ++k) {
                    if (k > 0) o.put(",");
                    o.number(v.array[k]);
                }
                o.put("]");
                break;
        }
    }
    if (c.field_count == 0) o.put("{");
    o.put("}");
    return o.ok ? static_cast<std::size_t>(o.p - out) : 0;
}

std::string channels_markdown() {
    std::string s = "| topic | schema | what | fields |\n|---|---|---|---|\n";
    for (const ChannelDef& c : kTable) {
        s += "| `";
        s += c.topic;
        s += "` | `";
        s += c.schema_name;
        s += "` | ";
        s += c.description;
        s += " | ";
        for (std::size_t i = 0; i < c.field_count; ++i) {
            if (i > 0) s += "; ";
            s += "`";
            s += c.fields[i].name;
            s += "`: ";
            s += c.fields[i].description;
        }
        s += " |\n";
    }
    return s;
}

}  // namespace hilbench::bench::telemetry
