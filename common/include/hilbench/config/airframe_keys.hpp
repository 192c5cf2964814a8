#pragma once
// The airframe's keys as both loaders read them: the vehicle file (the
// plant's rotors) and the gains file's model (the controller's), so that a
// frame name, a rotor list and their refusals read the same in both.
#include <functional>
#include <string>
#include <vector>

#include "hilbench/common/airframe.hpp"
#include "hilbench/config/key_table.hpp"

namespace YAML {
class Node;
}

namespace hilbench::config {

std::vector<std::string> frame_words();  // the named frames, for a key table
std::vector<std::string> spin_words();   // ccw, cw

// map's `frame` (airframe::kFrameNames); hex_plus when it has none.
airframe::Frame read_frame(const YAML::Node& map, const std::string& file);

// An explicit `rotors:` list of 4 to 12 mappings with `rotor_table`'s keys:
// each rotor's position_B_m and spin are read here, the rest of its keys
// (its coefficients) by `coefficients`.
airframe::Airframe read_rotor_list(const YAML::Node& list, const KeyTable& rotor_table, const std::string& file,
                                   const std::function<void(const YAML::Node&, airframe::Rotor&)>& coefficients);

// `frame` and `rotors` in one mapping: refused (which one is meant?).
void reject_frame_with_rotors(const YAML::Node& map, const std::string& file);

// airframe::check's refusal, at the rotor it names, else at map's `rotors`
// list, its `frame` or the map itself.
void require_flyable(const airframe::Airframe& a, const YAML::Node& map, const std::string& file);

}  // namespace hilbench::config
