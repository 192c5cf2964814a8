#pragma once
// report.html: one self-contained page per run for the person reviewing it
// (issue #17): the verdict table with each check's value and limit, the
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

#include "summary.hpp"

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

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& s);
// RFC 4648 base64.
std::string base64(const std::string& bytes);

}  // namespace hilbench::bench
