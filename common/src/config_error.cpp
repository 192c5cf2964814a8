#include "hilbench/config/config_error.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hilbench::config {
namespace {

std::string format(const std::string& file, int line, int column, const std::string& key,
                   const std::string& problem) {
    std::ostringstream s;
    s << file;
    if (line > 0) {
        s << ':' << line << ':' << column;
    }
    s << ": ";
    if (!key.empty()) {
        s << "key '" << key << "': ";
    }
    s << problem;
    return s.str();
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string key, std::string problem)
    : std::runtime_error(format(file, line, column, key, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

ConfigError error_at(const YAML::Node& node, const std::string& file, const std::string& key,
                     const std::string& problem) {
    const YAML::Mark m = node.Mark();
    // yaml-cpp marks are 0-based; -1 when the node has no position.
    const int line = m.line >= 0 ? m.line + 1 : 0;
    const int col = m.column >= 0 ? m.column + 1 : 0;
    return ConfigError(file, line, col, key, problem);
}

double read_number(const YAML::Node& map, const NumberSpec& spec, const std::string& file) {
    const YAML::Node n = map[spec.key];
    std::ostringstream expect;
    expect << "a finite number in [" << spec.min << ", " << spec.max << "] " << spec.unit;
    if (!n) {
        if (spec.required) {
            throw error_at(map, file, spec.key, "missing required key; expected " + expect.str());
        }
        return spec.default_value;
    }
    if (!n.IsScalar()) {
        throw error_at(n, file, spec.key, "expected " + expect.str() + ", got a " +
                                              (n.IsMap() ? "mapping" : n.IsSequence() ? "sequence" : "null"));
    }
    const std::string& text = n.Scalar();
    // Parse ourselves: yaml-cpp accepts ".nan"/".inf", which we reject, and
    // we want "12abc" to fail rather than read as 12.
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (text.empty() || end == begin || *end != '\0' || errno == ERANGE) {
        const std::string lower = text;
        if (text == ".nan" || text == ".NaN" || text == ".NAN" || text == ".inf" || text == "-.inf" ||
            text == ".Inf" || text == "-.Inf") {
            throw error_at(n, file, spec.key, "non-finite value '" + text + "'; expected " + expect.str());
        }
        throw error_at(n, file, spec.key, "'" + text + "' is not a number; expected " + expect.str());
    }
    if (!std::isfinite(v)) {
        throw error_at(n, file, spec.key, "non-finite value '" + text + "'; expected " + expect.str());
    }
    if (v < spec.min || v > spec.max) {
        throw error_at(n, file, spec.key, "value " + text + " out of range; expected " + expect.str());
    }
    return v;
}

bool read_bool(const YAML::Node& map, const char* key, bool default_value, const std::string& file) {
    const YAML::Node n = map[key];
    if (!n) {
        return default_value;
    }
    if (n.IsScalar()) {
        const std::string& t = n.Scalar();
        if (t == "true" || t == "True" || t == "TRUE") {
            return true;
        }
        if (t == "false" || t == "False" || t == "FALSE") {
            return false;
        }
    }
    throw error_at(n, file, key, "expected true or false");
}

std::string read_string(const YAML::Node& map, const char* key, const std::string& default_value, bool required,
                        const std::string& file) {
    const YAML::Node n = map[key];
    if (!n) {
        if (required) {
            throw error_at(map, file, key, "missing required key; expected a string");
        }
        return default_value;
    }
    if (!n.IsScalar()) {
        throw error_at(n, file, key, "expected a string");
    }
    return n.Scalar();
}

void reject_unknown_keys(const YAML::Node& map, const char* const* allowed, const std::string& file,
                         const std::string& context) {
    if (!map.IsMap()) {
        throw error_at(map, file, context, "expected a mapping of keys to values");
    }
    for (auto it = map.begin(); it != map.end(); ++it) {
        // A complex key ("? {a: 1}: ..." or "[a]: ...") is valid YAML but no
        // key of ours; as<std::string>() would throw a bare YAML exception
        // (found by the fuzzers, tests/fuzz/regressions/).
        if (!it->first.IsScalar()) {
            throw error_at(it->first, file, "(key)", "expected a plain key name in " + context + ", not a " +
                                                          (it->first.IsMap() ? "mapping" : it->first.IsSequence() ? "list" : "null"));
        }
        const std::string k = it->first.Scalar();
        bool ok = false;
        std::string list;
        for (const char* const* a = allowed; *a != nullptr; ++a) {
            ok = ok || k == *a;
            list += list.empty() ? "" : ", ";
            list += *a;
        }
        if (!ok) {
            throw error_at(it->first, file, k, "unknown key in " + context + "; allowed keys: " + list);
        }
    }
}

YAML::Node load_yaml_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw ConfigError(path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno));
    }
    try {
        YAML::Node root = YAML::Load(in);
        if (!root || root.IsNull()) {
            throw ConfigError(path, 1, 1, "", "file is empty; expected a mapping");
        }
        return root;
    } catch (const YAML::Exception& e) {
        throw ConfigError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                          "", "YAML syntax error: " + e.msg);
    }
}

}  // namespace hilbench::config
