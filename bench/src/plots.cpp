#include "plots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "hilbench/common/process.hpp"

namespace hilbench::bench {
namespace {

void write_script(const std::string& dir, const std::string& script) {
    std::ofstream gp(script);
    gp << "set datafile separator ','\nset terminal pngcairo size 1000,500 noenhanced\nset grid\nset key outside\n"
          "set xlabel 't [s]'\n"
       << "set output '" << dir << "/plots/roll.png'\nset ylabel 'roll [deg]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:2 with lines title 'reference', '' every ::1 using 1:3 with lines title 'roll'\n"
       << "set output '" << dir << "/plots/pitch.png'\nset ylabel 'pitch [deg]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:4 with lines title 'reference', '' every ::1 using 1:5 with lines title 'pitch'\n"
       << "set output '" << dir << "/plots/yaw_rate.png'\nset ylabel 'yaw rate [deg/s]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:6 with lines title 'reference', '' every ::1 using 1:7 with lines title 'yaw rate'\n"
       << "set output '" << dir << "/plots/rates.png'\nset ylabel 'body rate [deg/s]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:32 with lines title 'p* (rate mode)', '' every ::1 using 1:9 with lines title 'p', "
       << "'' every ::1 using 1:33 with lines title 'q* (rate mode)', '' every ::1 using 1:10 with lines title 'q'\n"
       << "set output '" << dir << "/plots/motors.png'\nset ylabel 'ESC command'\nset yrange [-0.05:1.05]\n"
       << "plot for [i=12:17] '" << dir << "/signals.csv' every ::1 using 1:i with lines title sprintf('motor %d', i-11), "
       << "1.0 with lines dt 2 lc 'black' title 'limit', 0.0 with lines dt 2 lc 'black' notitle\n"
       << "set autoscale y\nset output '" << dir << "/plots/disturbance.png'\nset ylabel 'torque [N m]'\n"
       << "plot '" << dir << "/signals.csv' every ::1 using 1:24 with lines title 'true d_x', '' every ::1 using 1:27 with lines title 'estimate d_x', "
       << "'' every ::1 using 1:25 with lines title 'true d_y', '' every ::1 using 1:28 with lines title 'estimate d_y'\n";
}

}  // namespace

std::string write_plots(const std::string& dir, bool wanted) {
    if (!wanted) return "plots not requested (--no-plots)";
    // gnuplot is optional: without it the run still passes, and the summary says so.
    const std::string gnuplot = "/usr/bin/gnuplot";
    if (::access(gnuplot.c_str(), X_OK) != 0) return "gnuplot not installed (Debian gnuplot-nox): no plots";
    const std::string script = dir + "/plots/plots.gp";
    write_script(dir, script);
    const auto child = process::spawn({gnuplot, script});
    if (child.pid <= 0) return "gnuplot could not be started; see plots/plots.gp";
    const int st = process::wait_for(child.pid);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) return "gnuplot failed; see plots/plots.gp";
    return "";
}

}  // namespace hilbench::bench
