#include "hilbench/config/airframe_keys.hpp"

#include <yaml-cpp/yaml.h>

#include "hilbench/common/enum_table.hpp"
#include "hilbench/config/config_error.hpp"

namespace hilbench::config {

namespace {
const NumberSpec kRotorPositionSpec{"position_B_m", "m", -5.0, 5.0, true, 0};
}  // namespace

std::vector<std::string> frame_words() { return enum_names(airframe::kFrameNames); }
std::vector<std::string> spin_words() { return {"ccw", "cw"}; }

airframe::Frame read_frame(const YAML::Node& map, const std::string& file) {
    if (!map["frame"]) return airframe::Frame::kHexPlus;
    const auto f = enum_parse(airframe::kFrameNames, read_string(map, "frame", "", true, file));
    if (!f) throw error_at(map["frame"], file, "frame", enum_expected(airframe::kFrameNames));
    return *f;
}

airframe::Airframe read_rotor_list(const YAML::Node& list, const KeyTable& rotor_table, const std::string& file,
                                   const std::function<void(const YAML::Node&, airframe::Rotor&)>& coefficients) {
    if (!list.IsSequence()) throw error_at(list, file, "rotors", "expected a list of rotors");
    if (list.size() < static_cast<std::size_t>(airframe::kMinRotors) ||
        list.size() > static_cast<std::size_t>(airframe::kMaxRotors)) {
        throw error_at(list, file, "rotors",
                       "expected " + std::to_string(airframe::kMinRotors) + " to " +
                           std::to_string(airframe::kMaxRotors) + " rotors, got " + std::to_string(list.size()));
    }
    airframe::Airframe a;
    a.count = static_cast<int>(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node r = list[i];
        if (!r.IsMap()) throw error_at(r, file, "rotors", "expected a rotor: a mapping with position_B_m and spin");
        reject_unknown_keys(r, rotor_table, file);
        auto& out = a.rotors[i];
        const YAML::Node pos = r["position_B_m"];
        if (!pos) throw error_at(r, file, "position_B_m", "is required: the rotor hub [x, y, z] in m (FRD)");
        if (!pos.IsSequence() || pos.size() != 3) throw error_at(pos, file, "position_B_m", "expected [x, y, z] in m (FRD)");
        for (std::size_t k = 0; k < 3; ++k) out.position_B_m[k] = number_value(pos[k], kRotorPositionSpec, file);
        const std::string spin = read_string(r, "spin", "", true, file);
        if (spin != "ccw" && spin != "cw") throw error_at(r["spin"], file, "spin", "expected ccw or cw");
        out.spin = spin == "ccw" ? 1 : -1;
        coefficients(r, out);
    }
    return a;
}

void reject_frame_with_rotors(const YAML::Node& map, const std::string& file) {
    if (map["frame"] && map["rotors"]) {
        throw error_at(map["rotors"], file, "rotors",
                       "expected either frame (a named airframe) or rotors (an explicit list), not both");
    }
}

void require_flyable(const airframe::Airframe& a, const YAML::Node& map, const std::string& file) {
    int bad = -1;
    const std::string problem = airframe::check(a, bad);
    if (problem.empty()) return;
    const YAML::Node rotors = map["rotors"];
    const YAML::Node at = rotors ? (bad >= 0 ? rotors[static_cast<std::size_t>(bad)] : rotors)
                                 : (map["frame"] ? map["frame"] : map);
    throw error_at(at, file, rotors ? "rotors" : "frame", problem);
}

}  // namespace hilbench::config
