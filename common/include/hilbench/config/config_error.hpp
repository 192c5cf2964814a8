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
bool read_bool(const YAML::Node& map, const char* key, bool default_value, const std::string& file);
std::string read_string(const YAML::Node& map, const char* key, const std::string& default_value, bool required,
                        const std::string& file);

// Rejects any key of `map` that is not in `allowed` (nullptr-terminated).
void reject_unknown_keys(const YAML::Node& map, const char* const* allowed, const std::string& file,
                         const std::string& context);

// Loads a YAML file; syntax errors become ConfigError with the parser's mark.
YAML::Node load_yaml_file(const std::string& path);

// ConfigError located at a node's mark.
ConfigError error_at(const YAML::Node& node, const std::string& file, const std::string& key,
                     const std::string& problem);

}  // namespace hilbench::config
