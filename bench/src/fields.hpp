#pragma once
// Field tables: one list per record type of its members, each with its JSON
// key, unit and meaning, drives that type's JSON writer, its reader and its
// JSON Schema, so that a field is named in one place.
//
// A described type has `static constexpr bool kDescribed = true;` and
//     template <class Self, class V> static void fields(Self& s, V&& v);
// which calls v(Field{...}, s.member) once per member, in the order written.
// Self is the type or its const form, so the one list serves writing (const)
// and reading. Members may be numbers, bool, strings, std::array, std::vector,
// std::optional (absent: not written, not required), StringPairs (a JSON
// object of strings) or described types (a JSON object). A key with a '/'
// nests: "mse_deg2/roll" is member roll of the object mse_deg2.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "hilbench/common/airframe.hpp"

namespace hilbench::bench::fields {

enum Flag : unsigned {
    kOmitEmpty = 1U << 0,     // an empty string or list is not written (and not required)
    kInfAsString = 1U << 1,   // +infinity is written "inf": JSON has no infinity
    kMachine = 1U << 2,       // measures the machine, not the run: differs between identical runs
    kPerRotor = 1U << 3,      // a list with one entry per rotor: 4 to 12 of them (common/airframe.hpp)
};

struct Field {
    std::string_view key;
    std::string_view unit;     // SI or the report surface's unit; "" for none
    std::string_view meaning;
    unsigned flags = 0;
    std::string_view name = {};  // a flat name where the key nests (a CSV column): the key when empty
    [[nodiscard]] std::string_view flat_name() const { return name.empty() ? key : name; }
};

// A JSON object of string values, in the order given.
using StringPairs = std::vector<std::pair<std::string, std::string>>;

// A summary that does not have the shape its schema gives.
struct ReadError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

template <class T>
concept Described = requires { T::kDescribed; };

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

inline nlohmann::json::json_pointer pointer(std::string_view key) {
    return nlohmann::json::json_pointer("/" + std::string(key));
}

// ---- writing ---------------------------------------------------------------

template <class T>
bool omitted(const T& v, unsigned flags) {
    if constexpr (IsOptional<T>::value) {
        return !v.has_value();
    } else if constexpr (std::is_same_v<T, std::string> || IsVector<T>::value) {
        return (flags & kOmitEmpty) != 0 && v.empty();
    } else {
        return false;
    }
}

template <class T>
nlohmann::json write(const T& v, unsigned flags = 0);

// One member into its object. Out of line (one copy per member type, not
// per field), as in every visitor below, so that a record's fields()
// compiles as a list of calls: inlining each field's JSON code there made
// summary.cpp take 28 s to compile with g++ -O2 rather than 18 s.
template <class X>
[[gnu::noinline]] void write_member(nlohmann::json& j, const Field& f, const X& x) {
    if (!omitted(x, f.flags)) j[pointer(f.key)] = write(x, f.flags);
}

template <class T>
nlohmann::json write(const T& v, unsigned flags) {
    using nlohmann::json;
    if constexpr (IsOptional<T>::value) {
        return write(*v, flags);
    } else if constexpr (Described<T>) {
        json j = json::object();
        T::fields(v, [&j](const Field& f, const auto& x) { write_member(j, f, x); });
        return j;
    } else if constexpr (std::is_same_v<T, StringPairs>) {
        json o = json::object();
        for (const auto& [k, s] : v) o[k] = s;
        return o;
    } else if constexpr (IsArray<T>::value || IsVector<T>::value) {
        json a = json::array();
        for (const auto& e : v) a.push_back(write(e, flags & ~static_cast<unsigned>(kOmitEmpty)));
        return a;
    } else if constexpr (std::is_floating_point_v<T>) {
        if ((flags & kInfAsString) != 0 && std::isinf(v) && v > 0) return "inf";
        return v;
    } else {
        static_assert(std::is_arithmetic_v<T> || std::is_same_v<T, std::string>, "a field of a type the table cannot write");
        return json(v);
    }
}

// ---- reading ---------------------------------------------------------------
// A missing key keeps the member's default; a value of the wrong kind is a
// ReadError (or nlohmann's type_error) naming nothing less than the file.

template <class T>
void read(const nlohmann::json& j, T& v, unsigned flags = 0);

template <class X>
[[gnu::noinline]] void read_member(const nlohmann::json& j, const Field& f, X& x) {
    const auto p = pointer(f.key);
    if (j.contains(p)) read(j.at(p), x, f.flags);
}

template <class T>
void read(const nlohmann::json& j, T& v, unsigned flags) {
    if constexpr (IsOptional<T>::value) {
        typename T::value_type x{};
        read(j, x, flags);
        v = std::move(x);
    } else if constexpr (Described<T>) {
        if (!j.is_object()) throw ReadError("expected an object");
        T::fields(v, [&j](const Field& f, auto& x) { read_member(j, f, x); });
    } else if constexpr (std::is_same_v<T, StringPairs>) {
        if (!j.is_object()) throw ReadError("expected an object of strings");
        v.clear();
        for (const auto& [k, s] : j.items()) v.emplace_back(k, s.template get<std::string>());
    } else if constexpr (IsArray<T>::value) {
        if (!j.is_array() || j.size() != v.size()) throw ReadError("expected a list of " + std::to_string(v.size()));
        for (std::size_t i = 0; i < v.size(); ++i) read(j[i], v[i], flags);
    } else if constexpr (IsVector<T>::value) {
        if (!j.is_array()) throw ReadError("expected a list");
        v.clear();
        for (const auto& e : j) {
            typename T::value_type x{};
            read(e, x, flags);
            v.push_back(std::move(x));
        }
    } else if constexpr (std::is_floating_point_v<T>) {
        if ((flags & kInfAsString) != 0 && j.is_string() && j.template get<std::string>() == "inf") {
            v = std::numeric_limits<T>::infinity();
        } else if (j.is_null()) {
            v = std::numeric_limits<T>::quiet_NaN();  // what a non-finite number is written as
        } else {
            v = j.template get<T>();
        }
    } else {
        v = j.template get<T>();
    }
}

// ---- schema ----------------------------------------------------------------

template <class T>
nlohmann::json schema(unsigned flags = 0);

// Puts a member's schema prop at f.key in the object schema s, making the
// objects a '/' key nests in on the way.
inline void place_member_schema(nlohmann::json& s, const Field& f, nlohmann::json prop, bool required) {
    using nlohmann::json;
    std::string d(f.meaning);
    if (!f.unit.empty()) d += " [" + std::string(f.unit) + "]";
    prop["description"] = d;
    // An annotation (validators ignore it): comparisons of two runs leave
    // such a field out (tests/bench/golden.sh).
    if ((f.flags & kMachine) != 0) prop["x-measures-machine"] = true;
    json* obj = &s;
    std::string_view rest = f.key;
    for (std::size_t slash; (slash = rest.find('/')) != std::string_view::npos; rest.remove_prefix(slash + 1)) {
        const std::string part(rest.substr(0, slash));
        json& sub = (*obj)["properties"][part];
        if (sub.is_null()) {
            sub = {{"type", "object"}, {"properties", json::object()}, {"additionalProperties", false}};
            (*obj)["required"].push_back(part);
        }
        obj = &sub;
    }
    (*obj)["properties"][std::string(rest)] = std::move(prop);
    if (required) (*obj)["required"].push_back(std::string(rest));
}

template <class X>
[[gnu::noinline]] void schema_member(nlohmann::json& s, const Field& f) {
    const bool required = !IsOptional<X>::value && !((f.flags & kOmitEmpty) != 0 &&
                                                     (std::is_same_v<X, std::string> || IsVector<X>::value));
    place_member_schema(s, f, schema<X>(f.flags), required);
}

// The object schema a described type's fields make.
template <class T>
nlohmann::json object_schema() {
    using nlohmann::json;
    json s = {{"type", "object"}, {"properties", json::object()}, {"additionalProperties", false}};
    T::fields(static_cast<const T&>(T{}), [&s](const Field& f, const auto& x) {
        schema_member<std::remove_cvref_t<decltype(x)>>(s, f);
    });
    return s;
}

template <class T>
nlohmann::json schema(unsigned flags) {
    using nlohmann::json;
    if constexpr (IsOptional<T>::value) {
        return schema<typename T::value_type>(flags);
    } else if constexpr (Described<T>) {
        return object_schema<T>();
    } else if constexpr (std::is_same_v<T, StringPairs>) {
        return {{"type", "object"}, {"additionalProperties", {{"type", "string"}}}};
    } else if constexpr (IsArray<T>::value) {
        const auto n = std::tuple_size_v<T>;
        return {{"type", "array"}, {"items", schema<typename T::value_type>(flags)}, {"minItems", n}, {"maxItems", n}};
    } else if constexpr (IsVector<T>::value) {
        const unsigned item_flags = flags & ~static_cast<unsigned>(kOmitEmpty | kPerRotor);
        if ((flags & kPerRotor) != 0) {
            return {{"type", "array"},
                    {"items", schema<typename T::value_type>(item_flags)},
                    {"minItems", airframe::kMinRotors},
                    {"maxItems", airframe::kMaxRotors}};
        }
        return {{"type", "array"}, {"items", schema<typename T::value_type>(item_flags)}};
    } else if constexpr (std::is_same_v<T, bool>) {
        return {{"type", "boolean"}};
    } else if constexpr (std::is_floating_point_v<T>) {
        if ((flags & kInfAsString) != 0) return {{"oneOf", json::array({{{"type", "number"}}, {{"const", "inf"}}})}};
        return {{"type", "number"}};
    } else if constexpr (std::is_integral_v<T>) {
        json s = {{"type", "integer"}};
        if constexpr (std::is_unsigned_v<T>) s["minimum"] = 0;
        return s;
    } else {
        static_assert(std::is_same_v<T, std::string>, "a field of a type the table cannot describe");
        return {{"type", "string"}};
    }
}

// ---- lines of text from a record -------------------------------------------
// A template such as "MSE {mse_attitude_deg2:.4f} deg^2 over {cycles:d} periods"
// names fields by their flat name (or key), then '.'-separated members of a
// nested record or indices of a list; after ':' a printf conversion for a
// double (f, g, e) or an integer (d), and a trailing '%' to print the value
// times 100. A name the table does not have prints as {?name} and clears
// `resolved`, so a test can hold every template to the table.

inline std::pair<std::string_view, std::string_view> split_path(std::string_view path) {
    const std::size_t dot = path.find('.');
    return dot == std::string_view::npos ? std::pair{path, std::string_view{}}
                                         : std::pair{path.substr(0, dot), path.substr(dot + 1)};
}

template <class T>
bool lookup(const T& v, std::string_view path, double& out) {
    if constexpr (IsOptional<T>::value) {
        return v.has_value() && lookup(*v, path, out);
    } else if constexpr (Described<T>) {
        const auto [head, rest] = split_path(path);
        bool found = false, ok = false;
        T::fields(v, [&, head = head, rest = rest](const Field& f, const auto& x) {
            if (found || (head != f.flat_name() && head != f.key)) return;
            found = true;
            ok = lookup(x, rest, out);
        });
        return ok;
    } else if constexpr (IsArray<T>::value || IsVector<T>::value) {
        const auto [head, rest] = split_path(path);
        std::size_t i = 0;
        for (char c : head) {
            if (c < '0' || c > '9') return false;
            i = i * 10 + static_cast<std::size_t>(c - '0');
        }
        return !head.empty() && i < v.size() && lookup(v[i], rest, out);
    } else if constexpr (std::is_arithmetic_v<T>) {
        if (!path.empty()) return false;
        out = static_cast<double>(v);
        return true;
    } else {
        return false;
    }
}

template <class T>
std::string format_fields(std::string_view templ, const T& record, bool* resolved = nullptr) {
    std::string out;
    bool all = true;
    for (std::size_t i = 0; i < templ.size();) {
        const std::size_t open = templ.find('{', i);
        if (open == std::string_view::npos) {
            out.append(templ.substr(i));
            break;
        }
        out.append(templ.substr(i, open - i));
        const std::size_t close = templ.find('}', open);
        if (close == std::string_view::npos) {
            out.append(templ.substr(open));
            all = false;
            break;
        }
        const std::string_view inner = templ.substr(open + 1, close - open - 1);
        const std::size_t colon = inner.find(':');
        const std::string_view name = inner.substr(0, colon);
        std::string conv(colon == std::string_view::npos ? std::string_view("g") : inner.substr(colon + 1));
        const bool percent = !conv.empty() && conv.back() == '%';
        if (percent) conv.pop_back();
        double v = 0;
        const char kind = conv.empty() ? 'g' : conv.back();
        if (!lookup(record, name, v) || (kind != 'f' && kind != 'g' && kind != 'e' && kind != 'd')) {
            out.append("{?").append(name).append("}");
            all = false;
        } else {
            if (percent) v *= 100.0;
            char buf[64];
            if (kind == 'd') {
                conv.back() = 'l';
                conv += "ld";
                std::snprintf(buf, sizeof buf, ("%" + conv).c_str(), static_cast<long long>(std::llround(v)));
            } else {
                std::snprintf(buf, sizeof buf, ("%" + conv).c_str(), v);
            }
            out.append(buf);
        }
        i = close + 1;
    }
    if (resolved != nullptr) *resolved = all;
    return out;
}

}  // namespace hilbench::bench::fields
