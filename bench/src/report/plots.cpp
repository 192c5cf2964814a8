#include "report/plots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "hilbench/common/process.hpp"

namespace hilbench::bench {
namespace {

// Six colours a reader tells apart, colour-blind safe (Okabe and Ito's
// palette, without its yellow, which vanishes on white); motors 7-12 take
// them again, dashed.
constexpr const char* kMotorColours[6] = {"#000000", "#E69F00", "#56B4E9", "#009E73", "#0072B2", "#D55E00"};
std::string motor_style(int i) {
    return std::string("lc '") + kMotorColours[i % 6] + "'" + (i >= 6 ? " dt 2" : "");
}
constexpr int kMotorCol = 12;  // signals.csv: motor1_esc is the 12th column (gnuplot counts from 1)
// signals.csv's columns after the n motor and n rotor columns (gnuplot
// counts from 1): the disturbance, its estimate and the rate references.
int dist_col(int rotors) { return kMotorCol + 2 * rotors; }

std::string gp_quote(const std::string& s) {
    std::string out;
    for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
    return out;
}

void write_script(const std::string& dir, const PlotContext& c, const std::string& script) {
    const std::string csv = "'" + gp_quote(dir) + "/signals.csv'";
    const std::string title = gp_quote(c.scenario + " - " + c.controller);
    std::ofstream gp(script);
    gp << "set datafile separator ','\nset terminal pngcairo size 1000,500 noenhanced\nset grid\nset key outside\n"
          "set xlabel 't [s]'\n";
    auto plot = [&](const char* file, const char* what, const char* ylabel, const std::string& body) {
        gp << "set output '" << gp_quote(dir) << "/plots/" << file << "'\nset title '" << gp_quote(what) << ": " << title
           << "'\nset ylabel '" << ylabel << "'\nplot " << body << "\n";
    };
    plot("roll.png", "roll", "roll [deg]",
         csv + " every ::1 using 1:2 with lines lw 2 lc '#999999' title 'reference', '' every ::1 using 1:3 with lines lc '#0072B2' title 'roll'");
    plot("pitch.png", "pitch", "pitch [deg]",
         csv + " every ::1 using 1:4 with lines lw 2 lc '#999999' title 'reference', '' every ::1 using 1:5 with lines lc '#0072B2' title 'pitch'");
    plot("yaw_rate.png", "yaw rate", "yaw rate [deg/s]",
         csv + " every ::1 using 1:6 with lines lw 2 lc '#999999' title 'reference', '' every ::1 using 1:7 with lines lc '#0072B2' title 'yaw rate'");
    plot("rates.png", "body rates", "body rate [deg/s]",
         csv + " every ::1 using 1:" + std::to_string(dist_col(c.rotors) + 8) +
             " with lines lw 2 lc '#E69F00' title 'p* (rate mode)', '' every ::1 using 1:9 with lines lc '#D55E00' title 'p', "
             "'' every ::1 using 1:" + std::to_string(dist_col(c.rotors) + 9) +
             " with lines lw 2 lc '#56B4E9' title 'q* (rate mode)', '' every ::1 using 1:10 with lines lc '#0072B2' title 'q'");
    // Motors: window means with their min-max range above, a raw zoom below.
    const std::string win = "'" + gp_quote(dir) + "/plots/motors_windows.csv'";
    gp << "set terminal pngcairo size 1000,800 noenhanced\nset output '" << gp_quote(dir) << "/plots/motors.png'\n"
       << "set multiplot layout 2,1 title 'motor commands: " << title << "'\n"
       << "set title 'mean over 0.1 s windows (lines) and the range within each window (shaded)'\n"
       << "set ylabel 'ESC command'\nset yrange [" << std::max(0.0, c.band_lo - 0.1) << ":" << std::min(1.05, c.band_hi + 0.1) << "]\n"
       << "set style fill transparent solid 0.15 noborder\nplot ";
    const int n = c.rotors;
    for (int i = 0; i < n; ++i) {
        gp << win << " using 1:" << 2 + n + i << ":" << 2 + 2 * n + i << " with filledcurves lc '" << kMotorColours[i % 6]
           << "' notitle, " << win << " using 1:" << 2 + i << " with lines lw 2 " << motor_style(i) << " title 'motor "
           << i + 1 << "', ";
    }
    gp << c.band_lo << " with lines dt 2 lc 'red' title 'mixer band', " << c.band_hi << " with lines dt 2 lc 'red' notitle\n";
    // The zoom: 0.4 s from t = 1 s (after the start-up), every command as sent.
    gp << "set title 'zoom: the commands as sent, every period (t = 1.0 - 1.4 s)'\nset xrange [1.0:1.4]\nplot ";
    for (int i = 0; i < n; ++i) {
        gp << csv << " every ::1 using 1:" << kMotorCol + i << " with steps lw 1.5 " << motor_style(i) << " title 'motor "
           << i + 1 << "', ";
    }
    gp << c.band_lo << " with lines dt 2 lc 'red' title 'mixer band', " << c.band_hi << " with lines dt 2 lc 'red' notitle\n"
       << "unset multiplot\nset autoscale\nset terminal pngcairo size 1000,500 noenhanced\nset style fill empty\n";
    // Disturbance: every axis, the true torque solid and the observer's estimate dashed, one colour per axis.
    const auto col = [&](int k) { return std::to_string(dist_col(c.rotors) + k); };
    plot("disturbance.png", "disturbance (solid) and estimate (dashed)", "torque [N m]",
         csv + " every ::1 using 1:" + col(0) + " with lines lc '#D55E00' title 'true d_x', '' every ::1 using 1:" + col(3) +
             " with lines dt 2 lw 2 lc '#D55E00' title 'estimate d_x', '' every ::1 using 1:" + col(1) +
             " with lines lc '#0072B2' title 'true d_y', '' every ::1 using 1:" + col(4) +
             " with lines dt 2 lw 2 lc '#0072B2' title 'estimate d_y', '' every ::1 using 1:" + col(2) +
             " with lines lc '#009E73' title 'true d_z', '' every ::1 using 1:" + col(5) +
             " with lines dt 2 lw 2 lc '#009E73' title 'estimate d_z'");
}

}  // namespace

bool write_motor_windows(const std::string& signals_csv, const std::string& out_csv, int window, int rotors) {
    std::ifstream in(signals_csv);
    std::ofstream out(out_csv);
    if (!in || !out || window < 1 || rotors < 1 || rotors > 12) return false;
    const int nm = rotors;
    std::string line;
    std::getline(in, line);  // header
    out << "t_s";
    for (const char* stat : {"mean", "min", "max"}) {
        for (int i = 1; i <= nm; ++i) out << "," << stat << i;
    }
    out << "\n";
    double sum[12] = {}, lo[12], hi[12], t = 0;
    int n = 0;
    auto reset = [&] {
        n = 0;
        for (int i = 0; i < nm; ++i) {
            sum[i] = 0;
            lo[i] = std::numeric_limits<double>::infinity();
            hi[i] = -std::numeric_limits<double>::infinity();
        }
    };
    auto emit = [&] {
        out << t;
        for (int i = 0; i < nm; ++i) out << "," << sum[i] / n;
        for (int i = 0; i < nm; ++i) out << "," << lo[i];
        for (int i = 0; i < nm; ++i) out << "," << hi[i];
        out << "\n";
    };
    reset();
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        std::string cell;
        double m[12] = {};
        for (int col = 1; std::getline(ss, cell, ','); ++col) {
            if (col == 1) t = std::strtod(cell.c_str(), nullptr);
            if (col >= kMotorCol && col < kMotorCol + nm) m[col - kMotorCol] = std::strtod(cell.c_str(), nullptr);
            if (col == kMotorCol + nm - 1) break;
        }
        for (int i = 0; i < nm; ++i) {
            sum[i] += m[i];
            lo[i] = std::min(lo[i], m[i]);
            hi[i] = std::max(hi[i], m[i]);
        }
        if (++n == window) {
            emit();
            reset();
        }
    }
    if (n > 0) emit();
    return static_cast<bool>(out);
}

std::string write_plots(const std::string& dir, const PlotContext& c, bool wanted) {
    if (!wanted) return "plots not requested (--no-plots)";
    // gnuplot is optional: without it the run still passes, and the summary says so.
    const std::string gnuplot = "/usr/bin/gnuplot";
    if (::access(gnuplot.c_str(), X_OK) != 0) return "gnuplot not installed (Debian gnuplot-nox): no plots";
    const int window = std::max(1, static_cast<int>(std::lround(0.1 / c.dt_s)));
    if (!write_motor_windows(dir + "/signals.csv", dir + "/plots/motors_windows.csv", window, c.rotors)) {
        return "could not write plots/motors_windows.csv from signals.csv: no plots";
    }
    const std::string script = dir + "/plots/plots.gp";
    write_script(dir, c, script);
    const auto child = process::spawn({gnuplot, script});
    if (child.pid <= 0) return "gnuplot could not be started; see plots/plots.gp";
    const int st = process::wait_for(child.pid);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) return "gnuplot failed; see plots/plots.gp";
    return "";
}

}  // namespace hilbench::bench
