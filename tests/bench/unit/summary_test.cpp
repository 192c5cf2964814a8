// summary.json: what the writer puts in, the reader gets back; metrics from
// a record, worked out by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "summary.hpp"

using namespace hilbench::bench;

TEST(Summary, MetricsFromARecord) {
    RunRecord r;
    for (int i = 1; i <= 4; ++i) {
        Row row;
        row.t_s = 0.5 * i;
        row.euler_deg[0] = 2;   // roll error 2
        row.euler_deg[1] = 1;   // pitch error 1
        row.motor[3] = 0.1 * i;
        r.rows.add(row);
    }
    for (double us : {40.0, 60.0, 150.0, 1e6}) r.add_latency(us);
    r.wall_s = 0.5;
    const Metrics m = summarise(r);
    EXPECT_DOUBLE_EQ(m.mse_roll_deg2, 4);
    EXPECT_DOUBLE_EQ(m.mse_pitch_deg2, 1);
    EXPECT_DOUBLE_EQ(m.mse_attitude_deg2, 2.5);
    EXPECT_DOUBLE_EQ(m.max_motor_cmd, 0.4);
    EXPECT_EQ(m.cycles, 4u);
    EXPECT_DOUBLE_EQ(m.sim_s, 2.0);
    EXPECT_DOUBLE_EQ(m.realtime_factor, 4.0);
    EXPECT_DOUBLE_EQ(m.latency_us.max, 1e6);
    ASSERT_EQ(m.latency_histogram.size(), 10u);
    EXPECT_EQ(m.latency_histogram[0].count, 1u);  // <= 50 us
    EXPECT_EQ(m.latency_histogram[1].count, 1u);  // <= 100 us
    EXPECT_EQ(m.latency_histogram[2].count, 1u);  // <= 200 us
    EXPECT_EQ(m.latency_histogram[9].count, 1u);  // beyond 20 ms
    EXPECT_TRUE(std::isinf(m.latency_histogram[9].le_us));
}

TEST(Summary, WriteThenReadGivesTheSameFields) {
    Summary s;
    s.scenario = "t";
    s.verdict = "fail";
    s.exit_code = 1;
    s.cause = "check 'x' failed";
    s.mode = "lockstep";
    s.interface = "virtual";
    s.controller_kind = "smc_dob_pid";
    s.injected_faults.push_back({"can_drop", 1.0, 2.0, std::string("to_bench")});
    s.checks.push_back({"x", false, false, 3.5, 2, "deg", "detail"});
    s.has_metrics = true;
    s.metrics.mse_attitude_deg2 = 9.17;
    s.metrics.cycles = 3750;
    s.metrics.codec_errors.count(hilbench::can::CodecStatus::kBadCrc);
    s.metrics.latency_us = {1, 2, 3, 4};
    s.metrics.realtime_options = {{"mlockall", "used"}};
    s.metrics.period_lateness_us = Percentiles{5, 6, 7, 8};
    s.warnings = {"w"};
    char dir[] = "/tmp/hil-summary.XXXXXX";
    ASSERT_NE(::mkdtemp(dir), nullptr);
    const std::string path = std::string(dir) + "/summary.json";
    ASSERT_TRUE(write_summary(path, s));
    const auto back = read_summary(path);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->verdict, "fail");
    EXPECT_EQ(back->exit_code, 1);
    EXPECT_EQ(back->cause, s.cause);
    ASSERT_EQ(back->injected_faults.size(), 1u);
    EXPECT_EQ(back->injected_faults[0].direction.value_or(""), "to_bench");
    ASSERT_EQ(back->checks.size(), 1u);
    EXPECT_DOUBLE_EQ(back->checks[0].value, 3.5);
    EXPECT_EQ(back->checks[0].detail, "detail");
    EXPECT_TRUE(back->has_metrics);
    EXPECT_DOUBLE_EQ(back->metrics.mse_attitude_deg2, 9.17);
    EXPECT_EQ(back->metrics.cycles, 3750u);
    EXPECT_EQ(back->metrics.codec_errors.of(hilbench::can::CodecStatus::kBadCrc), 1u);
    EXPECT_DOUBLE_EQ(back->metrics.latency_us.p999, 3);
    ASSERT_TRUE(back->metrics.period_lateness_us.has_value());
    EXPECT_DOUBLE_EQ(back->metrics.period_lateness_us->max, 8);
    ASSERT_EQ(back->metrics.realtime_options.size(), 1u);
    EXPECT_EQ(back->warnings, s.warnings);
    // crc_errors is written for readers of the file, from the counts.
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"crc_errors\": 1"), std::string::npos);
    std::remove(path.c_str());
    ::rmdir(dir);
}

TEST(Summary, MissingOrMalformedFilesReadAsNothing) {
    EXPECT_FALSE(read_summary("/nonexistent/summary.json").has_value());
    char dir[] = "/tmp/hil-summary.XXXXXX";
    ASSERT_NE(::mkdtemp(dir), nullptr);
    const std::string path = std::string(dir) + "/summary.json";
    std::ofstream(path) << "{\"verdict\": ";
    EXPECT_FALSE(read_summary(path).has_value());
    std::remove(path.c_str());
    ::rmdir(dir);
}
