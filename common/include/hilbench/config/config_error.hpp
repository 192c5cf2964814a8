#pragma once
// Errors from loading YAML configuration (vehicle, scenario, gains files).
// Every message names file:line:column, the key, and what was expected, so a
// user can fix the file without reading our code.
#include <stdexcept>
#include <string>

namespace YAML {
class Node;
}

namespace hilbench::config {

class ConfigError : public std::runtime_error {
public:
    ConfigError(std::string file, int line, int column, std::string key, std::string problem);
    [[nodiscard]] const std::string& file() const { return file_; }
    [[nodiscard]] int line() const { return line_; }      // 1-based; 0 when unknown
    [[nodiscard]] int column() const { return column_; }  // 1-based; 0 when unknown
    [[nodiscard]] const std::string& key() const { return key_; }

private:
    std::string file_;
    int line_;
    int column_;
    std::string key_;
};

// A numeric field: its unit, default (when optional) and closed valid range.
struct NumberSpec {
    const char* key;
    const char* unit;
    double min;
    double max;
    bool required;
    double default_value;
};

// Reads `spec.key` from mapping `map`: must be a finite number within
// [min, max]. Absent optional keys give the default.
double read_number(const YAML::Node& map, const NumberSpec& spec, const std::string& file);
// The value node itself (a list element, say): the same checks as
// read_number, with spec.key naming it in messages.
double number_value(const YAML::Node& value, const NumberSpec& spec, const std::string& file);
// As read_number, and the value must be a whole number written as one
// ("2", not "2.5" or "2e0"): counts, indices, seeds.
long long read_integer(const YAML::Node& map, const NumberSpec& spec, const std::string& file);
bool read_bool(const YAML::Node& map, const char* key, bool default_value, const std::string& file);
std::string read_string(const YAML::Node& map, const char* key, const std::string& default_value, bool required,
                        const std::string& file);

// A number as messages print it (%g).
std::string number_text(double v);

// "" when text is printable UTF-8 (no control characters, no invalid byte
// sequences), so that it can go into XML and terminals as it is; else what
// is wrong with it.
std::string printable_text_problem(const std::string& text);

// Rejects any key of `map` that is not in `allowed` (nullptr-terminated).
void reject_unknown_keys(const YAML::Node& map, const char* const* allowed, const std::string& file,
                         const std::string& context);

// The largest configuration file the loaders accept, bytes. A scenario with
// a recorded reference of 100 000 points is about 2.5 MB.
inline constexpr long long kMaxConfigFileBytes = 16LL * 1024 * 1024;

// Loads a YAML file: it must be a regular file (not a directory, FIFO or
// device) of at most kMaxConfigFileBytes, and no mapping in it may hold a key
// twice (the error names both lines). Syntax errors become ConfigError with
// the parser's mark.
YAML::Node load_yaml_file(const std::string& path);
// load_yaml_file in its two halves: the file's text, with the same checks
// and errors, and the document parsed from that text (errors name path).
std::string read_config_file(const std::string& path);
YAML::Node load_yaml_text(const std::string& text, const std::string& path);

// The regular-file check alone, for paths a file names: "" when usable,
// else what it is instead ("a directory", "a FIFO", "missing").
std::string regular_file_problem(const std::string& path);

// ConfigError located at a node's mark.
ConfigError error_at(const YAML::Node& node, const std::string& file, const std::string& key,
                     const std::string& problem);

}  // namespace hilbench::config
