// The protocol's message table. It mirrors can_protocol/hilbench.dbc, the
// source of truth; tests/can_protocol/dbc_consistency_test.cpp parses the DBC
// and compares every message and signal field with this table.
#include "hilbench/can_protocol/codec.hpp"

namespace hilbench::can {
namespace {

constexpr double kEsc = 2e-5;  // ESC command LSB: 50000 counts = full scale

constexpr SignalDef kSync[] = {
    {"SYNC_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"SYNC_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"SYNC_Mode", 12, 4, false, 1, 0, 0, 4, ""},
    {"SYNC_StepIndex", 16, 32, false, 1, 0, 0, 4294967295.0, ""},
    {"SYNC_Throttle", 48, 16, false, kEsc, 0, 0, 1, "1"},
};
constexpr SignalDef kAttitude[] = {
    {"ATT_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"ATT_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"ATT_Roll", 16, 16, true, 1e-4, 0, -3.1416, 3.1416, "rad"},
    {"ATT_Pitch", 32, 16, true, 1e-4, 0, -1.5708, 1.5708, "rad"},
    {"ATT_Yaw", 48, 16, true, 1e-4, 0, -3.1416, 3.1416, "rad"},
};
constexpr SignalDef kRates[] = {
    {"RATE_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"RATE_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"RATE_P", 16, 16, true, 1e-3, 0, -30, 30, "rad/s"},
    {"RATE_Q", 32, 16, true, 1e-3, 0, -30, 30, "rad/s"},
    {"RATE_R", 48, 16, true, 1e-3, 0, -30, 30, "rad/s"},
};
constexpr SignalDef kSetpoint[] = {
    {"SP_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"SP_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"SP_RollRef", 16, 16, true, 1e-4, 0, -0.5236, 0.5236, "rad"},
    {"SP_PitchRef", 32, 16, true, 1e-4, 0, -0.5236, 0.5236, "rad"},
    {"SP_YawRateRef", 48, 16, true, 1e-3, 0, -10, 10, "rad/s"},
};
constexpr SignalDef kRateSetpoint[] = {
    {"RSP_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"RSP_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"RSP_P", 16, 16, true, 1e-3, 0, -10, 10, "rad/s"},
    {"RSP_Q", 32, 16, true, 1e-3, 0, -10, 10, "rad/s"},
    {"RSP_R", 48, 16, true, 1e-3, 0, -10, 10, "rad/s"},
};
constexpr SignalDef kMotorsA[] = {
    {"MA_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"MA_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"MA_Motor1", 16, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MA_Motor2", 32, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MA_Motor3", 48, 16, false, kEsc, 0, 0, 1, "1", true},
};
constexpr SignalDef kMotorsB[] = {
    {"MB_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"MB_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"MB_Motor4", 16, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MB_Motor5", 32, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MB_Motor6", 48, 16, false, kEsc, 0, 0, 1, "1", true},
};
constexpr SignalDef kMotorsC[] = {
    {"MC_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"MC_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"MC_Motor7", 16, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MC_Motor8", 32, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MC_Motor9", 48, 16, false, kEsc, 0, 0, 1, "1", true},
};
constexpr SignalDef kMotorsD[] = {
    {"MD_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"MD_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"MD_Motor10", 16, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MD_Motor11", 32, 16, false, kEsc, 0, 0, 1, "1", true},
    {"MD_Motor12", 48, 16, false, kEsc, 0, 0, 1, "1", true},
};
constexpr SignalDef kStatus[] = {
    {"ST_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"ST_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"ST_Mode", 12, 4, false, 1, 0, 0, 4, ""},
    {"ST_Faults", 16, 8, false, 1, 0, 0, 255, ""},
    {"ST_StepEcho", 24, 24, false, 1, 0, 0, 16777215, ""},
    {"ST_ComputeTime", 48, 16, false, 1, 0, 0, 65535, "us"},
};
constexpr SignalDef kDob[] = {
    {"DOB_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"DOB_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"DOB_X", 16, 16, true, 1e-4, 0, -3, 3, "N.m"},
    {"DOB_Y", 32, 16, true, 1e-4, 0, -3, 3, "N.m"},
    {"DOB_Z", 48, 16, true, 1e-4, 0, -3, 3, "N.m"},
};
constexpr SignalDef kAutotune[] = {
    {"AT_CRC", 0, 8, false, 1, 0, 0, 255, ""},
    {"AT_Counter", 8, 4, false, 1, 0, 0, 15, ""},
    {"AT_State", 12, 2, false, 1, 0, 0, 2, ""},
    {"AT_Kp", 16, 16, false, 1e-4, 0, 0, 6.5535, "1"},
    {"AT_Delay", 32, 16, false, 1e-5, 0, 0, 0.65535, "s"},
    {"AT_Period", 48, 16, false, 1e-4, 0, 0, 6.5535, "s"},
};

template <std::size_t N>
constexpr std::uint8_t count(const SignalDef (&)[N]) {
    return static_cast<std::uint8_t>(N);
}

constexpr MessageDef kMessages[kMessageCount] = {
    {"BENCH_SYNC", 0x100, 8, 0xB100, 8, Node::kBench, kSync, count(kSync)},
    {"BENCH_ATTITUDE", 0x101, 8, 0xB101, 8, Node::kBench, kAttitude, count(kAttitude)},
    {"BENCH_RATES", 0x102, 8, 0xB102, 8, Node::kBench, kRates, count(kRates)},
    {"BENCH_SETPOINT", 0x103, 8, 0xB103, 8, Node::kBench, kSetpoint, count(kSetpoint)},
    {"BENCH_RATE_SETPOINT", 0x104, 8, 0xB104, 8, Node::kBench, kRateSetpoint, count(kRateSetpoint)},
    {"CTRL_MOTORS_A", 0x110, 8, 0xB110, 8, Node::kController, kMotorsA, count(kMotorsA)},
    {"CTRL_MOTORS_B", 0x111, 8, 0xB111, 8, Node::kController, kMotorsB, count(kMotorsB)},
    {"CTRL_STATUS", 0x112, 8, 0xB112, 8, Node::kController, kStatus, count(kStatus)},
    {"CTRL_DOB", 0x113, 8, 0xB113, 8, Node::kController, kDob, count(kDob)},
    {"CTRL_AUTOTUNE", 0x114, 8, 0xB114, 8, Node::kController, kAutotune, count(kAutotune)},
    {"CTRL_MOTORS_C", 0x115, 8, 0xB115, 8, Node::kController, kMotorsC, count(kMotorsC)},
    {"CTRL_MOTORS_D", 0x116, 8, 0xB116, 8, Node::kController, kMotorsD, count(kMotorsD)},
};

}  // namespace

const MessageDef* messages() noexcept { return kMessages; }
const MessageDef& message(Msg m) noexcept { return kMessages[static_cast<std::size_t>(m)]; }

const MessageDef* find_message(std::uint32_t id, bool extended) noexcept {
    if (extended) {
        return nullptr;  // the protocol uses 11-bit IDs only
    }
    for (const auto& m : kMessages) {
        if (m.id == id) {
            return &m;
        }
    }
    return nullptr;
}

}  // namespace hilbench::can
