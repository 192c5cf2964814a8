#pragma once
// The run's telemetry channels: one table from which signals.mcap's schema
// and channel records, the JSON of every message, the live stream's
// advertisements and docs/live.md's channel list all come. Messages are
// JSON objects whose keys are the table's fields in the table's order;
// each channel's schema is a JSON Schema (draft 2020-12) built from the
// same fields. Numbers are written as signals.csv writes them (%.9g), and a
// number that is not finite as null.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hilbench::bench::telemetry {

enum class Kind : std::uint8_t {
    kNumber,       // a double (null when not finite)
    kInteger,      // a signed 64-bit integer
    kBool,
    kString,       // JSON-escaped on output
    kNumberArray,  // doubles, one per rotor
    kJson,         // a value already formatted as JSON (an array of objects)
};

struct Field {
    const char* name;
    Kind kind;
    const char* description;  // with its unit
};

enum class Channel : std::uint8_t {
    kAttitude,
    kRates,
    kSensors,
    kMotors,
    kRotors,
    kDisturbance,
    kStatus,
    kTiming,
    kCan,
    kEvents,
    kChecks,
    kVerdict,
};
inline constexpr std::size_t kChannels = 12;

// /checks: the checks' running values, every this much simulated time.
inline constexpr double kChecksInterval_s = 0.1;

struct ChannelDef {
    Channel id;
    const char* topic;
    const char* schema_name;
    const char* description;
    const Field* fields;
    std::size_t field_count;
};

// The table, in Channel order.
const ChannelDef& channel(Channel c);
const ChannelDef& channel(std::size_t i);

// A JSON Schema of the channel's messages.
std::string json_schema(const ChannelDef& c);
// The fields of one entry of /verdict's checks (a kJson field's items).
const ChannelDef& check_entry();

// One field's value, as its Kind reads it.
struct Value {
    double number = 0;
    std::int64_t integer = 0;
    bool boolean = false;
    std::string_view text;  // kString, kJson
    const double* array = nullptr;
    int array_n = 0;
};

// Formats a message: values[i] for c.fields[i]; c is channel(...) or
// check_entry() (their keys are worked out once). Returns the length written
// into out, or 0 when cap is too small (kMaxMessage always suffices for the
// numeric channels; text is bounded by its caller).
std::size_t format_message(const ChannelDef& c, const Value* values, char* out, std::size_t cap);
inline constexpr std::size_t kMaxMessage = 4096;

// docs/live.md's table of the channels (topic, schema, fields).
std::string channels_markdown();

}  // namespace hilbench::bench::telemetry
