// The DBC file is the source of truth: parse it here, independently of the
// codec, and compare every message and signal with the C++ table.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "hilbench/can_protocol/codec.hpp"

using namespace hilbench::can;

namespace {

struct DbcSignal {
    int start = 0, length = 0;
    bool little_endian = true, is_signed = false;
    double factor = 0, offset = 0, min = 0, max = 0;
    std::string unit;
    bool has_comment = false;
};
struct DbcMessage {
    std::uint32_t id = 0;
    std::string name, sender;
    int dlc = 0;
    std::map<std::string, DbcSignal> signals;
    std::vector<std::string> order;
    bool has_comment = false;
    int cycle_ms = -1, data_id = -1;
};
struct Dbc {
    std::map<std::uint32_t, DbcMessage> messages;
    std::set<std::pair<std::uint32_t, std::string>> value_tables;
    // (message, signal) whose value table names the raw value with every
    // bit set "no_rotor".
    std::set<std::pair<std::uint32_t, std::string>> no_rotor;
};

Dbc parse(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << "cannot open " << path;
    Dbc dbc;
    const std::regex bo(R"re(^BO_ (\d+) (\w+): (\d+) (\w+)\s*$)re");
    const std::regex sg(
        R"re(^ SG_ (\w+) : (\d+)\|(\d+)@([01])([+-]) \(([-+0-9.eE]+),([-+0-9.eE]+)\) \[([-+0-9.eE]+)\|([-+0-9.eE]+)\] "([^"]*)" (\w+)\s*$)re");
    const std::regex cm_bo(R"re(^CM_ BO_ (\d+) ".+";\s*$)re");
    const std::regex cm_sg(R"re(^CM_ SG_ (\d+) (\w+) ".+";\s*$)re");
    const std::regex ba(R"re(^BA_ "(\w+)" BO_ (\d+) (\d+);\s*$)re");
    const std::regex val(R"re(^VAL_ (\d+) (\w+) .+;\s*$)re");
    std::string line;
    DbcMessage* current = nullptr;
    std::smatch m;
    while (std::getline(in, line)) {
        if (std::regex_match(line, m, bo)) {
            const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
            auto& msg = dbc.messages[id];
            msg.id = id;
            msg.name = m[2];
            msg.dlc = std::stoi(m[3]);
            msg.sender = m[4];
            current = &msg;
        } else if (std::regex_match(line, m, sg)) {
            EXPECT_NE(current, nullptr) << "SG_ outside BO_: " << line;
            DbcSignal s;
            s.start = std::stoi(m[2]);
            s.length = std::stoi(m[3]);
            s.little_endian = m[4] == "1";
            s.is_signed = m[5] == "-";
            s.factor = std::stod(m[6]);
            s.offset = std::stod(m[7]);
            s.min = std::stod(m[8]);
            s.max = std::stod(m[9]);
            s.unit = m[10];
            current->signals[m[1]] = s;
            current->order.push_back(m[1]);
        } else if (std::regex_match(line, m, cm_bo)) {
            dbc.messages[static_cast<std::uint32_t>(std::stoul(m[1]))].has_comment = true;
        } else if (std::regex_match(line, m, cm_sg)) {
            dbc.messages[static_cast<std::uint32_t>(std::stoul(m[1]))].signals[m[2]].has_comment = true;
        } else if (std::regex_match(line, m, ba)) {
            auto& msg = dbc.messages[static_cast<std::uint32_t>(std::stoul(m[2]))];
            (m[1] == "GenMsgCycleTime" ? msg.cycle_ms : msg.data_id) = std::stoi(m[3]);
        } else if (std::regex_match(line, m, val)) {
            const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
            dbc.value_tables.insert({id, m[2]});
            const auto& msg = dbc.messages[id];
            const auto sit = msg.signals.find(m[2]);
            const std::string all_ones =
                sit == msg.signals.end() ? "?" : std::to_string((1ull << sit->second.length) - 1);
            if (line.find(" " + all_ones + " \"no_rotor\"") != std::string::npos) dbc.no_rotor.insert({id, m[2]});
        } else if (line.rfind(" SG_", 0) == 0 || line.rfind("BO_ ", 0) == 0) {
            ADD_FAILURE() << "unparsed DBC line: " << line;
        }
    }
    return dbc;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

}  // namespace

TEST(DbcConsistency, EveryMessageAndSignalMatchesTheCodecTable) {
    const Dbc dbc = parse(HILBENCH_DBC_PATH);
    ASSERT_EQ(dbc.messages.size(), kMessageCount);
    for (std::size_t i = 0; i < kMessageCount; ++i) {
        const MessageDef& def = messages()[i];
        const auto it = dbc.messages.find(def.id);
        ASSERT_NE(it, dbc.messages.end()) << def.name << " missing from the DBC";
        const DbcMessage& m = it->second;
        EXPECT_EQ(m.name, def.name);
        EXPECT_EQ(m.dlc, def.dlc) << def.name;
        EXPECT_EQ(m.sender, def.sender == Node::kBench ? "Bench" : "Controller") << def.name;
        EXPECT_TRUE(m.has_comment) << def.name << " has no CM_";
        EXPECT_EQ(m.cycle_ms, def.cycle_ms) << def.name;
        EXPECT_EQ(m.data_id, def.data_id) << def.name;
        ASSERT_EQ(m.order.size(), def.signal_count) << def.name;
        for (std::uint8_t s = 0; s < def.signal_count; ++s) {
            const SignalDef& sd = def.signals[s];
            EXPECT_EQ(m.order[s], sd.name) << "signal order in " << def.name;
            const auto sit = m.signals.find(sd.name);
            ASSERT_NE(sit, m.signals.end()) << sd.name;
            const DbcSignal& ds = sit->second;
            EXPECT_EQ(ds.start, sd.start_bit) << sd.name;
            EXPECT_EQ(ds.length, sd.length) << sd.name;
            EXPECT_TRUE(ds.little_endian) << sd.name;
            EXPECT_EQ(ds.is_signed, sd.is_signed) << sd.name;
            EXPECT_TRUE(same(ds.factor, sd.factor)) << sd.name;
            EXPECT_TRUE(same(ds.offset, sd.offset)) << sd.name;
            EXPECT_TRUE(same(ds.min, sd.min)) << sd.name;
            EXPECT_TRUE(same(ds.max, sd.max)) << sd.name;
            EXPECT_EQ(ds.unit, sd.unit) << sd.name;
            EXPECT_TRUE(ds.has_comment) << sd.name << " has no CM_";
            EXPECT_EQ(dbc.no_rotor.count({def.id, sd.name}) == 1, sd.has_none)
                << sd.name << ": the codec's has_none and the DBC's 'no_rotor' value (every bit set) must agree";
        }
    }
    // Value tables for the modes and the fault flags.
    EXPECT_TRUE(dbc.value_tables.count({0x100, "SYNC_Mode"}));
    EXPECT_TRUE(dbc.value_tables.count({0x112, "ST_Mode"}));
    EXPECT_TRUE(dbc.value_tables.count({0x112, "ST_Faults"}));
}
