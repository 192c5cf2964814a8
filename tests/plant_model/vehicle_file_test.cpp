// Vehicle YAML: the shipped file loads; every kind of bad file is rejected
// with its line number, the key and what was expected.
#include <gtest/gtest.h>

#include <string>

#include "hilbench/plant_model/vehicle.hpp"

using hilbench::config::ConfigError;
using hilbench::plant::load_vehicle;
using hilbench::plant::load_vehicle_from_string;

namespace {

const std::string kGood =
    "name: test\n"                                  // line 1
    "mass_kg: 1.8\n"                                // 2
    "arm_length_m: 0.275\n"                         // 3
    "Ixx_kgm2: 0.0227\n"                            // 4
    "Iyy_kgm2: 0.0227\n"                            // 5
    "Izz_kgm2: 0.0443\n"                            // 6
    "thrust_coeff_N_per_radps2: 1.42e-5\n"          // 7
    "torque_coeff_Nm_per_radps2: 2.36e-7\n"         // 8
    "motor_time_constant_s: 0.04\n"                 // 9
    "rotor_speed_per_cmd_radps: 800\n"              // 10
    "rotor_speed_limit_radps: 820\n";               // 11

std::string replace_line(int line, const std::string& text) {
    std::string out;
    int n = 1;
    std::size_t pos = 0;
    while (pos < kGood.size()) {
        const std::size_t end = kGood.find('\n', pos);
        out += n == line ? text : kGood.substr(pos, end - pos);
        out += '\n';
        pos = end + 1;
        ++n;
    }
    return out;
}

void expect_rejected(const std::string& yaml, int line, const std::string& key, const std::string& needle) {
    try {
        load_vehicle_from_string(yaml, "vehicle.yaml");
        ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.key(), key) << e.what();
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("vehicle.yaml:" + std::to_string(line) + ":"), std::string::npos)
            << e.what();
    }
}

}  // namespace

TEST(VehicleFile, ShippedF550Loads) {
    const auto p = load_vehicle(std::string(HILBENCH_VEHICLES_DIR) + "/f550.yaml");
    EXPECT_EQ(p.name, "F550-class hexacopter");
    EXPECT_DOUBLE_EQ(p.arm_length_m, 0.275);
    // Hover speed sits well inside the ESC range: margin for control.
    const double hover_cmd = p.hover_speed_radps() / p.rotor_speed_per_cmd_radps;
    EXPECT_GT(hover_cmd, 0.4);
    EXPECT_LT(hover_cmd, 0.7);
}

TEST(VehicleFile, GoodTextLoadsWithDefaults) {
    const auto p = load_vehicle_from_string(kGood, "vehicle.yaml");
    EXPECT_DOUBLE_EQ(p.esc_cmd_max, 1.0);
    EXPECT_DOUBLE_EQ(p.Ixy_kgm2, 0.0);
}

TEST(VehicleFile, UnknownKey) { expect_rejected(kGood + "arm_lenght_m: 0.3\n", 12, "arm_lenght_m", "unknown key"); }

TEST(VehicleFile, WrongType) {
    expect_rejected(replace_line(3, "arm_length_m: [0.2, 0.3]"), 3, "arm_length_m", "got a sequence");
    expect_rejected(replace_line(3, "arm_length_m: long"), 3, "arm_length_m", "is not a number");
    expect_rejected(replace_line(3, "arm_length_m: 0.275m"), 3, "arm_length_m", "is not a number");
}

TEST(VehicleFile, OutOfRange) {
    expect_rejected(replace_line(3, "arm_length_m: 275"), 3, "arm_length_m", "out of range");
    expect_rejected(replace_line(9, "motor_time_constant_s: -0.04"), 9, "motor_time_constant_s", "out of range");
}

TEST(VehicleFile, NonFinite) {
    expect_rejected(replace_line(4, "Ixx_kgm2: .nan"), 4, "Ixx_kgm2", "non-finite");
    expect_rejected(replace_line(4, "Ixx_kgm2: .inf"), 4, "Ixx_kgm2", "non-finite");
    expect_rejected(replace_line(4, "Ixx_kgm2: 1e999"), 4, "Ixx_kgm2", "not a number");
}

TEST(VehicleFile, MissingRequiredKey) {
    // The error points at the mapping that lacks the key (line 1).
    expect_rejected(replace_line(7, "# no thrust coefficient"), 1, "thrust_coeff_N_per_radps2", "missing required key");
}

TEST(VehicleFile, UnphysicalInertia) {
    expect_rejected(replace_line(6, "Izz_kgm2: 0.09"), 6, "Izz_kgm2", "not physical");
}

TEST(VehicleFile, CrossFieldEscRange) {
    expect_rejected(kGood + "esc_cmd_min: 0.8\nesc_cmd_max: 0.2\n", 13, "esc_cmd_max", "greater than esc_cmd_min");
}

TEST(VehicleFile, SyntaxErrorHasPosition) {
    try {
        load_vehicle_from_string("name: x\nmass_kg: [1, 2\n", "vehicle.yaml");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_GE(e.line(), 2) << e.what();
        EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
    }
}

TEST(VehicleFile, MissingFileIsAClearError) {
    EXPECT_THROW(load_vehicle("/nonexistent/vehicle.yaml"), ConfigError);
}

// Found by the gains and scenario fuzzers (tests/fuzz/regressions/): a
// complex key is valid YAML, and used to escape as a bare YAML exception.
TEST(VehicleFile, ComplexKeyIsAnErrorNotACrash) {
    expect_rejected(kGood + "? {a: 1}\n: 2\n", 12, "(key)", "plain key");
    expect_rejected(kGood + "[a, b]: 2\n", 12, "(key)", "plain key");
}
