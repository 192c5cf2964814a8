#include "hilbench/config/config_error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <map>

#include <cerrno>
#include <cstdio>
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
    if (!n) {
        if (spec.required) {
            std::ostringstream expect;
            expect << "a finite number in [" << spec.min << ", " << spec.max << "] " << spec.unit;
            throw error_at(map, file, spec.key, "missing required key; expected " + expect.str());
        }
        return spec.default_value;
    }
    return number_value(n, spec, file);
}

double number_value(const YAML::Node& n, const NumberSpec& spec, const std::string& file) {
    // The expectation text is built only for a message: this runs once per
    // number of a file (100 000 times for a long recorded reference).
    auto expect = [&spec] {
        std::ostringstream e;
        e << "a finite number in [" << spec.min << ", " << spec.max << "] " << spec.unit;
        return e;
    };
    if (!n.IsScalar()) {
        throw error_at(n, file, spec.key, "expected " + expect().str() + ", got a " +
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
            throw error_at(n, file, spec.key, "non-finite value '" + text + "'; expected " + expect().str());
        }
        throw error_at(n, file, spec.key, "'" + text + "' is not a number; expected " + expect().str());
    }
    if (!std::isfinite(v)) {
        throw error_at(n, file, spec.key, "non-finite value '" + text + "'; expected " + expect().str());
    }
    if (v < spec.min || v > spec.max) {
        throw error_at(n, file, spec.key, "value " + text + " out of range; expected " + expect().str());
    }
    return v;
}

long long read_integer(const YAML::Node& map, const NumberSpec& spec, const std::string& file) {
    const double v = read_number(map, spec, file);
    const YAML::Node n = map[spec.key];
    if (!n) return static_cast<long long>(spec.default_value);
    // Digits only (with a sign): 2.5, 2.0 and 2e0 are refused, so nothing is
    // silently truncated.
    const std::string& text = n.Scalar();
    std::size_t i = (text[0] == '-' || text[0] == '+') ? 1 : 0;
    bool digits = i < text.size();
    for (; i < text.size(); ++i) digits = digits && text[i] >= '0' && text[i] <= '9';
    if (!digits) {
        std::ostringstream expect;
        expect << "an integer in [" << spec.min << ", " << spec.max << "] " << spec.unit;
        throw error_at(n, file, spec.key, "'" + text + "' is not an integer; expected " + expect.str());
    }
    return static_cast<long long>(v);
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

std::string number_text(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

std::string printable_text_problem(const std::string& text) {
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x20 || c == 0x7F) {
            char b[64];
            std::snprintf(b, sizeof b, "control character 0x%02X at position %zu", c, i);
            return b;
        }
        // UTF-8: the lead byte says how many continuation bytes follow.
        const std::size_t n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : 9;
        if (n == 9 || (n == 1 && c < 0xC2)) return "invalid UTF-8 at position " + std::to_string(i);
        for (std::size_t k = 1; k <= n; ++k) {
            if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) {
                return "invalid UTF-8 at position " + std::to_string(i);
            }
        }
        i += n + 1;
    }
    return "";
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

std::string regular_file_problem(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return std::string("cannot open file: ") + std::strerror(errno);
    if (S_ISREG(st.st_mode)) return "";
    if (S_ISDIR(st.st_mode)) return "is a directory; expected a regular file";
    if (S_ISFIFO(st.st_mode)) return "is a FIFO; expected a regular file";
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device; expected a regular file";
    if (S_ISSOCK(st.st_mode)) return "is a socket; expected a regular file";
    return "is not a regular file";
}

namespace {

// Reads a whole regular file; never blocks on a FIFO (O_NONBLOCK, and the
// type is checked on the opened descriptor, so a path swapped after the
// check is caught too).
std::string read_regular_file(const std::string& path) {
    if (const std::string p = regular_file_problem(path); !p.empty()) throw ConfigError(path, 0, 0, "", p);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw ConfigError(path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw ConfigError(path, 0, 0, "", "is not a regular file");
    }
    if (st.st_size > kMaxConfigFileBytes) {
        ::close(fd);
        throw ConfigError(path, 0, 0, "", "file of " + std::to_string(st.st_size) + " bytes; at most " +
                                              std::to_string(kMaxConfigFileBytes) + " bytes are accepted");
    }
    std::string text(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fd);
    text.resize(got);
    return text;
}

// Every mapping in the document, at any depth: a key given twice is an
// error at its second place, naming the first (yaml-cpp keeps both and
// silently returns the first).
void reject_duplicate_keys(const YAML::Node& n, const std::string& path) {
    if (n.IsSequence()) {
        for (const auto& e : n) reject_duplicate_keys(e, path);
        return;
    }
    if (!n.IsMap()) return;
    std::map<std::string, int> first_line;
    for (auto it = n.begin(); it != n.end(); ++it) {
        if (it->first.IsScalar()) {
            const std::string& k = it->first.Scalar();
            const int line = it->first.Mark().line + 1;
            if (const auto f = first_line.find(k); f != first_line.end()) {
                throw error_at(it->first, path, k, "duplicate key: already given on line " + std::to_string(f->second) +
                                                       " (a key may appear once in a mapping)");
            }
            first_line.emplace(k, line);
        }
        reject_duplicate_keys(it->second, path);
    }
}

}  // namespace

std::string read_config_file(const std::string& path) { return read_regular_file(path); }

YAML::Node load_yaml_text(const std::string& text, const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw ConfigError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                          "", "YAML syntax error: " + e.msg);
    }
    if (!root || root.IsNull()) {
        throw ConfigError(path, 1, 1, "", "file is empty; expected a mapping");
    }
    reject_duplicate_keys(root, path);
    return root;
}

YAML::Node load_yaml_file(const std::string& path) { return load_yaml_text(read_regular_file(path), path); }

}  // namespace hilbench::config
