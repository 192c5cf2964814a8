#pragma once
// The PNG plots of a run, drawn by gnuplot from signals.csv.
#include <string>

namespace hilbench::bench {

// Writes out_dir/plots/{roll,pitch,yaw_rate,rates,motors,disturbance}.png.
// Returns a note for summary.json when no plots were made ("" when they were).
std::string write_plots(const std::string& out_dir, bool wanted);

}  // namespace hilbench::bench
