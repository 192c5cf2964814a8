#pragma once
// The PNG plots of a run, drawn by gnuplot from signals.csv.
#include <string>

namespace hilbench::bench {

// What every plot's title and the motor plot's band need.
struct PlotContext {
    std::string scenario;    // the scenario's name
    std::string controller;  // kind and gains file, as the title shows them
    double dt_s = 0.008;
    double band_lo = 0, band_hi = 1;  // the mixer's band (ESC units), drawn on the motor plot
    int rotors = 6;                   // the airframe's: signals.csv's motor and rotor columns
};

// Writes out_dir/plots/{roll,pitch,yaw_rate,rates,motors,disturbance}.png.
// The motor plot shows each motor's mean over 0.1 s windows with its
// min-max range (plots/motors_windows.csv, written from signals.csv), and a
// 0.4 s zoom of the raw commands. Returns a note for summary.json when no
// plots were made ("" when they were).
std::string write_plots(const std::string& out_dir, const PlotContext& c, bool wanted);

// The per-window motor statistics from signals.csv: one row per `window`
// rows, t of the window's end, then mean, min and max of each motor. False
// when signals.csv cannot be read or written out.
bool write_motor_windows(const std::string& signals_csv, const std::string& out_csv, int window, int rotors = 6);

}  // namespace hilbench::bench
