// Sweep expansion: the grid's order, the Monte Carlo seeds and the values
// written into the scenario and gains documents.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "sweep/sweep_plan.hpp"

using namespace hilbench::bench;

namespace {

SweepTarget target(bool gains, std::vector<std::string> path) { return SweepTarget{gains, std::move(path)}; }

// Every run of the sweep, each built from its index alone, as chunks build them.
std::vector<PlannedRun> plan_runs(const Sweep& sw, const YAML::Node& base_sc, const YAML::Node& base_gains) {
    std::vector<PlannedRun> runs;
    for (long long i = 0; i < planned_runs(sw); ++i) runs.push_back(plan_run(sw, base_sc, base_gains, i));
    return runs;
}

const char* kScenario = R"(
name: base
disturbances:
  - {axis: x, seed: 1}
  - {axis: y, seed: 2}
sensors: {seed: 3}
)";
const char* kGains = R"(
smc: {roll: {K1: 0.5}, pitch: {K1: 0.5}}
pid: {roll: {Kc: 3.6}}
)";

}  // namespace

TEST(SweepPlan, GridVariesTheFirstParameterFastestThenSeeds) {
    Sweep sw;
    sw.parameters = {{"K1", {target(true, {"smc", "roll", "K1"}), target(true, {"smc", "pitch", "K1"})}, {0.2, 0.4, 0.8}, {}},
                     {"Kc", {target(true, {"pid", "roll", "Kc"})}, {1.5, 3}, {}}};
    sw.mc_runs = 2;
    sw.mc_first_seed = 100;
    sw.mc_seeds = {target(false, {"disturbances", "1", "seed"}), target(false, {"sensors", "seed"})};
    const auto runs = plan_runs(sw, YAML::Load(kScenario), YAML::Load(kGains));
    ASSERT_EQ(runs.size(), 3u * 2u * 2u);
    // Run 0..1: K1 0.2, Kc 1.5, seeds 100 and 101; run 2: K1 0.4.
    EXPECT_EQ(runs[0].values, (std::vector<double>{0.2, 1.5}));
    EXPECT_EQ(runs[1].values, (std::vector<double>{0.2, 1.5}));
    EXPECT_EQ(runs[0].seed, 100);
    EXPECT_EQ(runs[1].seed, 101);
    EXPECT_EQ(runs[2].values, (std::vector<double>{0.4, 1.5}));
    EXPECT_EQ(runs[6].values, (std::vector<double>{0.2, 3.0}));
    EXPECT_EQ(runs[11].values, (std::vector<double>{0.8, 3.0}));
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, static_cast<int>(i));
    // Every target of a parameter gets the value, as written in the file.
    EXPECT_EQ(runs[4].gains["smc"]["roll"]["K1"].as<std::string>(), "0.8");
    EXPECT_EQ(runs[4].gains["smc"]["pitch"]["K1"].as<std::string>(), "0.8");
    EXPECT_EQ(runs[4].gains["pid"]["roll"]["Kc"].as<std::string>(), "1.5");
    // Seed targets: the base seed, and far apart for the second target.
    EXPECT_EQ(runs[1].scenario["disturbances"][1]["seed"].as<long long>(), 101);
    EXPECT_EQ(runs[1].scenario["sensors"]["seed"].as<long long>(), 101 + 1'000'003);
    EXPECT_EQ(runs[1].scenario["disturbances"][0]["seed"].as<int>(), 1);  // not a target: untouched
}

TEST(SweepPlan, RunsAreIndependentCopiesOfTheBase) {
    Sweep sw;
    sw.parameters = {{"K1", {target(true, {"smc", "roll", "K1"})}, {1, 2}, {}}};
    const YAML::Node base_gains = YAML::Load(kGains);
    const auto runs = plan_runs(sw, YAML::Load(kScenario), base_gains);
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].seed, -1);
    EXPECT_EQ(runs[0].gains["smc"]["roll"]["K1"].as<std::string>(), "1");
    EXPECT_EQ(runs[1].gains["smc"]["roll"]["K1"].as<std::string>(), "2");
    EXPECT_EQ(base_gains["smc"]["roll"]["K1"].as<double>(), 0.5);
}

TEST(SweepPlan, WalkFindsScalarsOnlyAndIndexesLists) {
    const YAML::Node sc = YAML::Load(kScenario);
    YAML::Node n;
    EXPECT_TRUE(walk(sc, {"disturbances", "0", "seed"}, n));
    EXPECT_EQ(n.as<int>(), 1);
    EXPECT_FALSE(walk(sc, {"disturbances", "2", "seed"}, n));  // no such index
    EXPECT_FALSE(walk(sc, {"disturbances", "x"}, n));         // not an index
    EXPECT_FALSE(walk(sc, {"sensors"}, n));                   // a mapping, not a scalar
    EXPECT_EQ(target_text(target(true, {"smc", "roll", "K1"})), "gains:smc.roll.K1");
    EXPECT_EQ(sweep_number(0.1 + 0.2), "0.3");
}

// A chunk builds its runs one index at a time: each from its index alone,
// with the values and seed the grid's order gives it (worked out by hand).
TEST(SweepPlan, ARunIsBuiltFromItsIndexAlone) {
    Sweep sw;
    sw.parameters = {{"K1", {target(true, {"smc", "roll", "K1"})}, {0.2, 0.4, 0.8}, {}},
                     {"Kc", {target(true, {"pid", "roll", "Kc"})}, {1.5, 3}, {}}};
    sw.mc_runs = 2;
    sw.mc_first_seed = 100;
    sw.mc_seeds = {target(false, {"sensors", "seed"})};
    EXPECT_EQ(planned_runs(sw), 12);
    std::vector<double> values;
    long long seed = 0;
    plan_point(sw, 11, values, seed);
    EXPECT_EQ(values, (std::vector<double>{0.8, 3.0}));
    EXPECT_EQ(seed, 101);
    plan_point(sw, 7, values, seed);  // grid point 3 (K1 0.2, Kc 3), its second seed
    EXPECT_EQ(values, (std::vector<double>{0.2, 3.0}));
    EXPECT_EQ(seed, 101);
    const PlannedRun r = plan_run(sw, YAML::Load(kScenario), YAML::Load(kGains), 7);
    EXPECT_EQ(r.index, 7);
    EXPECT_EQ(r.gains["smc"]["roll"]["K1"].as<std::string>(), "0.2");
    EXPECT_EQ(r.gains["pid"]["roll"]["Kc"].as<std::string>(), "3");
    EXPECT_EQ(r.scenario["sensors"]["seed"].as<long long>(), 101);
    Sweep grid_only = sw;
    grid_only.mc_runs = 0;
    EXPECT_EQ(planned_runs(grid_only), 6);
    plan_point(grid_only, 5, values, seed);
    EXPECT_EQ(values, (std::vector<double>{0.8, 3.0}));
    EXPECT_EQ(seed, -1);
}
