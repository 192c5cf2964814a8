// summary.json: every field the writer puts in, the reader gets back; metrics
// from a record, worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "hilbench/testing/temp_dir.hpp"
#include "report/summary.hpp"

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

namespace {

using hilbench::bench::fields::Described;
using hilbench::bench::fields::Field;
using hilbench::bench::fields::IsArray;
using hilbench::bench::fields::IsOptional;
using hilbench::bench::fields::IsVector;
using hilbench::bench::fields::StringPairs;

// Gives every field of a described type a value of its own (numbers count
// up, strings name their number, optionals are set, lists get two entries),
// so that a reader that drops or swaps a field cannot give the same record.
struct Filler {
    int next = 1;
    template <class T>
    void fill(T& v) {
        if constexpr (IsOptional<T>::value) {
            typename T::value_type x{};
            fill(x);
            v = x;
        } else if constexpr (Described<T>) {
            T::fields(v, [this](const Field&, auto& x) { fill(x); });
        } else if constexpr (std::is_same_v<T, StringPairs>) {
            v = {{"k" + std::to_string(next), "v" + std::to_string(next)}, {"z" + std::to_string(next + 1), "w"}};
            next += 2;
        } else if constexpr (IsArray<T>::value) {
            for (auto& e : v) fill(e);
        } else if constexpr (IsVector<T>::value) {
            v.resize(2);
            for (auto& e : v) fill(e);
        } else if constexpr (std::is_same_v<T, bool>) {
            v = (next++ % 2) == 0;
        } else if constexpr (std::is_same_v<T, std::string>) {
            v = "s" + std::to_string(next++);
        } else if constexpr (std::is_floating_point_v<T>) {
            v = 0.25 * next++;  // exact in binary, so equality is the test
        } else {
            v = static_cast<T>(next++ % 250);  // fits every integer kind the tables use
        }
    }
};

// Every leaf of a record as "key = value" (numbers in hex float, exact), in
// the table's order: two records are equal field by field when their lists are.
struct Flattener {
    std::vector<std::string> leaves;
    template <class T>
    void walk(const std::string& key, const T& v) {
        if constexpr (IsOptional<T>::value) {
            if (v) walk(key, *v);
            else leaves.push_back(key + " absent");
        } else if constexpr (Described<T>) {
            T::fields(v, [&](const Field& f, const auto& x) { walk(key + "/" + std::string(f.key), x); });
        } else if constexpr (std::is_same_v<T, StringPairs>) {
            for (const auto& [k, s] : v) leaves.push_back(key + "/" + k + " = " + s);
        } else if constexpr (IsArray<T>::value || IsVector<T>::value) {
            leaves.push_back(key + " size " + std::to_string(v.size()));
            for (std::size_t i = 0; i < v.size(); ++i) walk(key + "/" + std::to_string(i), v[i]);
        } else if constexpr (std::is_same_v<T, std::string>) {
            leaves.push_back(key + " = " + v);
        } else {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%a", static_cast<double>(v));
            leaves.push_back(key + " = " + buf);
        }
    }
};

template <class T>
std::vector<std::string> flat(const T& v) {
    Flattener f;
    f.walk("", v);
    return f.leaves;
}

// The number of leaves the table of T has, with every optional set.
template <class T>
int leaves() {
    Filler f;
    T t{};
    f.fill(t);
    return f.next - 1;
}

}  // namespace

TEST(Summary, EveryFieldOfTheTableRoundTrips) {
    Summary s;
    Filler{}.fill(s);
    // Values the fill cannot give by counting: the infinite last histogram
    // edge is written as "inf" and must come back as infinity.
    s.metrics->latency_histogram.back().le_us = std::numeric_limits<double>::infinity();
    hilbench::testing::TempDir dir("hil-summary");
    const std::string path = dir.path + "/summary.json";
    ASSERT_TRUE(write_summary(path, s));
    const auto back = read_summary(path);
    ASSERT_TRUE(back.has_value());
    const auto want = flat(s), got = flat(*back);
    ASSERT_EQ(want.size(), got.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(want[i], got[i]);
    // The walk reached every member: a count far above the handful a
    // hand-written test checks, and the nested blocks among them.
    EXPECT_GT(leaves<Summary>(), 150);
    EXPECT_TRUE(std::isinf(back->metrics->latency_histogram.back().le_us));
    EXPECT_EQ(back->link->start->rx_over_errors, s.link->start->rx_over_errors);
}

TEST(Summary, AbsentOptionalsAndEmptyListsAreLeftOutAndReadBackAbsent) {
    Summary s;
    s.metrics = Metrics{};
    hilbench::testing::TempDir dir("hil-summary");
    const std::string path = dir.path + "/summary.json";
    ASSERT_TRUE(write_summary(path, s));
    const std::string text = hilbench::testing::slurp(path);
    for (const char* key : {"\"warnings\"", "\"plots_note\"", "\"link\"", "\"autotune\"", "\"period_lateness_us\"",
                            "\"realtime_options\"", "\"first_unencodable_s\""}) {
        EXPECT_EQ(text.find(key), std::string::npos) << key << " written though absent or empty";
    }
    EXPECT_NE(text.find("\"injected_faults\": []"), std::string::npos) << "an empty list that is not optional is written";
    const auto back = read_summary(path);
    ASSERT_TRUE(back.has_value());
    EXPECT_FALSE(back->link.has_value());
    EXPECT_FALSE(back->metrics->autotune.has_value());
    EXPECT_TRUE(back->metrics.has_value());
}

TEST(Summary, AValueOfTheWrongShapeMakesTheFileUnreadable) {
    hilbench::testing::TempDir dir("hil-summary");
    EXPECT_FALSE(read_summary(dir.file("a.json", R"({"verdict": 3})")).has_value());
    EXPECT_FALSE(read_summary(dir.file("b.json", R"({"metrics": {"motor_band": [0.1]}})")).has_value());
    EXPECT_FALSE(read_summary(dir.file("c.json", R"({"metrics": []})")).has_value());
    EXPECT_FALSE(read_summary(dir.file("d.json", R"({"checks": {"name": "x"}})")).has_value());
    const auto ok = read_summary(dir.file("e.json", R"({"verdict": "pass", "metrics": {"mse_deg2": {"roll": null}}})"));
    ASSERT_TRUE(ok.has_value()) << "a non-finite number (written as null) reads back";
    EXPECT_TRUE(std::isnan(ok->metrics->mse_roll_deg2));
}

TEST(Summary, SweepColumnsComeFromTheTable) {
    std::vector<std::string> names;
    Metrics m;
    m.cycles = 7;
    double cycles = -1;
    for_each_column(m, [&](std::string_view n, double v) {
        names.emplace_back(n);
        if (n == "cycles") cycles = v;
    });
    const std::vector<std::string> want = {"mse_roll_deg2", "mse_pitch_deg2", "mse_attitude_deg2", "max_motor_cmd",
                                           "motor_ripple_rms", "motor_band_edge_fraction", "cycles", "deadline_misses",
                                           "lost_frames", "wall_s"};
    EXPECT_EQ(names, want);
    EXPECT_EQ(cycles, 7);
}

TEST(Summary, MissingOrMalformedFilesReadAsNothing) {
    EXPECT_FALSE(read_summary("/nonexistent/summary.json").has_value());
    hilbench::testing::TempDir dir("hil-summary");
    EXPECT_FALSE(read_summary(dir.file("summary.json", "{\"verdict\": ")).has_value());
}

TEST(Summary, VerdictLinesNameOnlyFieldsOfTheTable) {
    Metrics m;
    m.mse_roll_deg2 = 1.5;
    m.cycles = 3750;
    m.motor_band = {0.279, 0.859};
    m.motor_band_edge_fraction = 0.331;
    m.latency_us.p99 = 6.4;
    for (const char* line : kVerdictMetricLines) {
        bool resolved = false;
        const std::string text = hilbench::bench::fields::format_fields(line, m, &resolved);
        EXPECT_TRUE(resolved) << text;
    }
    const std::string first = hilbench::bench::fields::format_fields(kVerdictMetricLines[0], m);
    EXPECT_NE(first.find("MSE roll/pitch/attitude: 1.5000 / "), std::string::npos) << first;
    EXPECT_NE(first.find("3750 cycles"), std::string::npos) << first;
    const std::string second = hilbench::bench::fields::format_fields(kVerdictMetricLines[1], m);
    EXPECT_NE(second.find("33.1 % of motor samples at the band's edges [0.279, 0.859]"), std::string::npos) << second;
    EXPECT_NE(hilbench::bench::fields::format_fields(kVerdictMetricLines[2], m).find("p50/p99/max 0/6/0 us"),
              std::string::npos);
}

TEST(Summary, ATemplateNamingWhatTheTableDoesNotHaveIsCaught) {
    Metrics m;
    bool resolved = true;
    const std::string t = hilbench::bench::fields::format_fields("{mse_rol_deg2:.4f} and {latency_us.p42:.0f}", m, &resolved);
    EXPECT_FALSE(resolved);
    EXPECT_EQ(t, "{?mse_rol_deg2} and {?latency_us.p42}");
    hilbench::bench::fields::format_fields("{motor_band.2:.3f}", m, &resolved);
    EXPECT_FALSE(resolved) << "an index past the list";
    hilbench::bench::fields::format_fields("{cycles:s}", m, &resolved);
    EXPECT_FALSE(resolved) << "a conversion that is not a number's";
    EXPECT_EQ(hilbench::bench::fields::format_fields("{cycles:d} of {mse_deg2/roll:.1f}", m, &resolved), "0 of 0.0");
    EXPECT_TRUE(resolved) << "a field is found by its key as well as by its flat name";
}
