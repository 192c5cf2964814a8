#pragma once
// report.html: one self-contained page per run for the person reviewing
// it: the verdict table with each check's value and limit, the
// plots (gnuplot's PNGs, embedded as data: URIs), the injected faults on a
// timeline, the latency histogram, the bus and link statistics and the
// plant's integrator figures. No network, no scripts: it opens from disk,
// from a CI artifact or an e-mail attachment alike.
//
// sweep_report.html: the same for a sweep: its result table and the
// attitude MSE against each swept parameter (mean +- sigma over the runs
// that share a value: Table 3 as a curve), drawn by gnuplot.
#include <string>
#include <vector>

#include "report/summary.hpp"

namespace hilbench::bench {

// The plots the run report embeds (plots/NAME.png), in page order; each is
// an <img id="plot-NAME"> in the page.
inline const std::vector<std::string>& report_plot_names() {
    static const std::vector<std::string> names = {"roll", "pitch", "yaw_rate", "rates", "motors", "disturbance"};
    return names;
}

// Writes out_dir/report.html from the summary and out_dir/plots/*.png (a
// missing plot is named as missing, with plots_note). False with error when
// it cannot be written.
bool write_run_report(const std::string& out_dir, const Summary& s, std::string& error);

// One run of a sweep, as its report lists it.
struct SweepRunRow {
    long index = 0;
    std::vector<double> values;  // one per parameter
    long long seed = -1;         // -1: no Monte Carlo seed
    std::string iface, dir;      // dir relative to the sweep's output directory
    std::string verdict = "not run";  // pass | fail | incomplete | not run (no result)
    bool has_metrics = false;
    double mse_attitude_deg2 = 0, max_motor_cmd = 0, lost_frames = 0;
    std::string cause;
};

// Writes out_dir/sweep_report.html: the sweep's verdict, its result table
// (the runs given: every run of a small sweep, else those that did not pass
// and the worst; the page says which when fewer than sweep_summary's runs),
// and per parameter the attitude MSE against the value (mean +- sigma where
// several runs share it, their min and max), drawn by gnuplot when it is
// installed and `plots` (plots/sweep_NAME.png, embedded); `sweep_summary` is
// sweep_summary.json's content.
bool write_sweep_report(const std::string& out_dir, const nlohmann::json& sweep_summary,
                        const std::vector<std::string>& parameter_names, const std::vector<SweepRunRow>& runs,
                        bool plots, std::string& error);

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& s);
// RFC 4648 base64.
std::string base64(const std::string& bytes);

}  // namespace hilbench::bench
