#pragma once
// The JSON Schemas the bench publishes (bench/schema/), each generated from
// the field tables of what it describes: `hilbench schema KIND` prints one.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hilbench::bench {

// The kinds `schema_text` knows, in the order `hilbench schema --help` lists them.
std::vector<std::string> schema_kinds();
// The schema as indented JSON text; nullopt for a kind not in schema_kinds().
std::optional<std::string> schema_text(std::string_view kind);

// The telemetry channels of signals.mcap and --live (report/channels.hpp),
// as docs/live.md's markdown table or as JSON (id as --live advertises it,
// topic, schema name, description, JSON Schema): `hilbench channels`.
std::string telemetry_channels(bool markdown);

}  // namespace hilbench::bench
