// The sweep report's MSE plot (html_report.cpp) for the sweeps that give
// gnuplot little to draw: a sweep stopped after one run, or before any run
// had an MSE. gnuplot's warnings about empty data or ranges would land on
// the user's terminal; the report must say what it could not draw instead.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hilbench/testing/temp_dir.hpp"
#include "report/html_report.hpp"

using hilbench::bench::write_sweep_report;
using nlohmann::json;

namespace {

// The sweep's output folder, with the plots folder run_sweep makes.
struct SweepDir : hilbench::testing::TempDir {
    SweepDir() : TempDir("hil-sweep-report") { std::filesystem::create_directory(path + "/plots"); }
};

// One value of "length" with the given MSE statistics (null: no run had one).
json summary_with(const json& mean, const json& sd, const json& lo, const json& hi, int runs) {
    json row = {{"value", 600.0}, {"runs", runs}, {"passed", 0}, {"mse_attitude_deg2_mean", mean},
                {"mse_attitude_deg2_sd", sd}, {"mse_attitude_deg2_min", lo}, {"mse_attitude_deg2_max", hi}};
    return {{"sweep", "stopped"}, {"verdict", "incomplete"}, {"runs", 150}, {"not_run", 150 - runs},
            {"cause", "interrupted"}, {"per_parameter", {{"length", json::array({row})}}}};
}

using hilbench::testing::slurp;

bool have_gnuplot() { return ::access("/usr/bin/gnuplot", X_OK) == 0; }

}  // namespace

TEST(SweepReport, OneRunAtOneValueIsPlottedWithoutGnuplotWarnings) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian: gnuplot-nox; ./hil installs it)";
    SweepDir d;
    std::string error;
    ::testing::internal::CaptureStderr();  // gnuplot inherits the descriptor
    const bool ok = write_sweep_report(d.path, summary_with(0.2, nullptr, 0.2, 0.2, 1), {"length"}, {}, true, error);
    const std::string err = ::testing::internal::GetCapturedStderr();
    ASSERT_TRUE(ok) << error;
    EXPECT_EQ(err, "") << "gnuplot warned";
    EXPECT_EQ(::access((d.path + "/plots/sweep_length.png").c_str(), R_OK), 0) << "no plot";
    EXPECT_NE(slurp(d.path + "/sweep_report.html").find("id=\"plot-sweep-length\""), std::string::npos);
}

TEST(SweepReport, NoRunWithAnMseGivesANoteAndNoPlot) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian: gnuplot-nox; ./hil installs it)";
    SweepDir d;
    std::string error;
    ::testing::internal::CaptureStderr();
    const bool ok = write_sweep_report(d.path, summary_with(nullptr, nullptr, nullptr, nullptr, 0), {"length"}, {}, true, error);
    const std::string err = ::testing::internal::GetCapturedStderr();
    ASSERT_TRUE(ok) << error;
    EXPECT_EQ(err, "") << "gnuplot warned";
    EXPECT_NE(::access((d.path + "/plots/sweep_length.png").c_str(), R_OK), 0) << "a plot of nothing";
    EXPECT_NE(slurp(d.path + "/sweep_report.html").find("no plot of length (no run has an attitude MSE yet)"), std::string::npos);
}
