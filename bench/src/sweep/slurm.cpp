// --engine slurm: a campaign (sweep.hpp) planned here, its chunks one Slurm
// job array, its aggregation a job that waits for the array (afterany), so
// it runs whatever became of the chunks.
#include "hilbench/bench/sweep.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

namespace fs = std::filesystem;

// A program by name, found on PATH as a shell would; the name when not found.
std::string on_path(const std::string& name) {
    if (name.find('/') != std::string::npos) return name;
    const char* path = std::getenv("PATH");
    std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
    for (std::size_t a = 0; a <= dirs.size();) {
        const std::size_t c = std::min(dirs.find(':', a), dirs.size());
        const std::string cand = (c > a ? dirs.substr(a, c - a) : std::string(".")) + "/" + name;
        if (::access(cand.c_str(), X_OK) == 0) return cand;
        a = c + 1;
    }
    return name;
}

// A command's exit status and output, standard and error together (through
// a file in dir).
int capture(std::vector<std::string> args, const std::string& dir, std::string& out) {
    const std::string file = dir + "/.hilbench-capture-" + std::to_string(::getpid());
    args[0] = on_path(args[0]);
    const auto r = process::spawn(args, file);
    if (r.pid <= 0) {
        out = "cannot start " + args[0];
        return -1;
    }
    const int st = process::wait_for(r.pid);
    std::ifstream f(file);
    std::ostringstream ss;
    ss << f.rdbuf();
    out = ss.str();
    std::error_code ec;
    fs::remove(file, ec);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The cluster's MaxArraySize (scontrol show config), kSlurmDefaultMaxArraySize (Slurm's default)
// when it cannot be read.
long max_array_size(const std::string& dir) {
    std::string out;
    if (capture({"scontrol", "show", "config"}, dir, out) != 0) return kSlurmDefaultMaxArraySize;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("MaxArraySize", 0) == 0) {
            const auto eq = line.find('=');
            if (eq != std::string::npos) return std::max(1L, std::atol(line.c_str() + eq + 1));
        }
    }
    return kSlurmDefaultMaxArraySize;
}

// A path as a POSIX shell reads it, in single quotes.
std::string sh_quote(const std::string& s) {
    std::string o = "'";
    for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return o + "'";
}

bool write_script(const std::string& path, const std::string& command) {
    std::ofstream f(path);
    f << "#!/bin/sh\n# written by hilbench sweep --engine slurm\nexec " << command << "\n";
    f.close();
    return static_cast<bool>(f) && ::chmod(path.c_str(), 0755) == 0;
}

std::vector<std::string> common_args(const SlurmOptions& so) {
    std::vector<std::string> a;
    if (!so.partition.empty()) a.push_back("--partition=" + so.partition);
    for (const auto& x : so.sbatch_args) a.push_back(x);
    return a;
}

// Submits; "" and the job id, or why not.
std::string submit(std::vector<std::string> args, const std::string& dir, std::string& job) {
    args.insert(args.begin(), {"sbatch", "--parsable"});
    std::string out;
    const int rc = capture(args, dir, out);
    if (rc != 0) return "sbatch failed (exit " + std::to_string(rc) + "): " + out;
    // --parsable: the last line is "ID" or "ID;cluster" (warnings may come before it).
    const std::string last = out.substr(out.find_last_of('\n') == std::string::npos ? 0 : out.find_last_of('\n') + 1);
    job = last.substr(0, last.find(';'));
    if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos) return "sbatch printed no job id: " + out;
    return "";
}

long results_in(const std::string& dir) {
    long n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + "/results", ec)) {
        const auto name = e.path().filename().string();
        n += name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0 ? 1 : 0;
    }
    return n;
}

// Until neither job is in the queue; false when stopped (both cancelled).
bool wait_for_jobs(const std::string& array_job, const std::string& agg_job, const std::string& dir, long runs, bool progress,
                   const std::atomic<bool>& stop) {
    double next = 0;
    for (;;) {
        std::string out;
        if (capture({"squeue", "-h", "-j", array_job + "," + agg_job, "-o", "%i"}, dir, out) == 0 && out.empty()) return true;
        if (stop.load()) {
            std::string ignored;
            (void)capture({"scancel", array_job, agg_job}, dir, ignored);
            return false;
        }
        if (progress && clock::monotonic_s() > next) {
            next = clock::monotonic_s() + 5;
            std::fprintf(stderr, "[sweep] %ld / %ld runs have a result (slurm jobs %s, %s)\n", results_in(dir), runs,
                         array_job.c_str(), agg_job.c_str());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
}

}  // namespace

long default_chunk_size(long runs, long max_array) {
    // At least 1000 runs a task: on the two-node test cluster a task cost
    // the scheduler and its start about 0.3 s besides its runs, and with
    // 1 s runs (2.4 ms each) chunks of 100 kept the cluster flying half of
    // the time, chunks of 1000 most of it (docs/campaigns.md). And the
    // array within MaxArraySize (its indices run 0 .. MaxArraySize - 1).
    constexpr long kMinRunsPerTask = 1000;
    const long tasks = std::clamp((runs + kMinRunsPerTask - 1) / kMinRunsPerTask, 1L, std::max(1L, max_array));
    return (runs + tasks - 1) / tasks;
}

int run_sweep_slurm(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop) {
    const std::string dir = fs::absolute(o.out_dir).lexically_normal().string();
    // Slurm is checked before anything is written.
    std::error_code ec;
    const std::string scratch = fs::temp_directory_path(ec).string();
    std::string out;
    if (capture({"sbatch", "--version"}, scratch, out) != 0) {
        std::fprintf(stderr, "hilbench sweep: --engine slurm: sbatch does not run (%s); is slurm-client installed and SLURM_CONF set?\n",
                     out.c_str());
        return 2;
    }
    const long n_runs = static_cast<long>(sweep_runs(sw));
    const long chunk = o.slurm.chunk_size > 0 ? o.slurm.chunk_size : default_chunk_size(n_runs, max_array_size(scratch));
    std::string err;
    if (const int rc = plan_campaign(sw, dir, chunk, err, o.keep_all); rc != 0) {
        std::fprintf(stderr, "hilbench sweep: %s\n", err.c_str());
        return rc;
    }
    fs::create_directories(dir + "/slurm", ec);
    if (ec) {
        std::fprintf(stderr, "hilbench sweep: cannot create %s/slurm: %s\n", dir.c_str(), ec.message().c_str());
        return 3;
    }
    const long chunks = (n_runs + chunk - 1) / chunk;
    const std::string exe = sh_quote(o.hilbench_exe), qdir = sh_quote(dir);
    if (!write_script(dir + "/slurm/chunk.sh", exe + " sweep-run-chunk " + qdir + " --chunk \"$SLURM_ARRAY_TASK_ID\" --workers " +
                                                   std::to_string(std::max(1, o.slurm.cpus_per_task)) + (o.keep_all ? " --keep-all" : "")) ||
        !write_script(dir + "/slurm/aggregate.sh", exe + " sweep-aggregate " + qdir)) {
        std::fprintf(stderr, "hilbench sweep: cannot write the job scripts in %s/slurm\n", dir.c_str());
        return 3;
    }
    std::vector<std::string> a = common_args(o.slurm);
    a.insert(a.end(), {"--array=0-" + std::to_string(chunks - 1), "--job-name=hilbench-" + sw.name,
                       "--output=" + dir + "/slurm/chunk-%a.out", "--cpus-per-task=" + std::to_string(o.slurm.cpus_per_task)});
    if (!o.slurm.time_limit.empty()) a.push_back("--time=" + o.slurm.time_limit);
    if (!o.slurm.licenses.empty()) a.push_back("--licenses=" + o.slurm.licenses);
    a.push_back(dir + "/slurm/chunk.sh");
    std::string array_job, agg_job;
    if (err = submit(a, dir, array_job); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep: %s\n", err.c_str());
        return 3;
    }
    std::vector<std::string> g = common_args(o.slurm);
    g.insert(g.end(), {"--dependency=afterany:" + array_job, "--job-name=hilbench-" + sw.name + "-aggregate",
                       "--output=" + dir + "/slurm/aggregate.out", dir + "/slurm/aggregate.sh"});
    if (err = submit(g, dir, agg_job); !err.empty()) {
        std::fprintf(stderr, "hilbench sweep: %s (the array job %s is submitted)\n", err.c_str(), array_job.c_str());
        return 3;
    }
    const nlohmann::json jobs = {{"array_job", array_job}, {"aggregate_job", agg_job}, {"chunks", chunks}, {"chunk_size", chunk}};
    write_file_atomic(dir + "/slurm/jobs.json", jobs.dump(2) + "\n");
    std::printf("sweep %s: %ld runs in %ld chunks of %ld: slurm array job %s, aggregation job %s\n", sw.name.c_str(), n_runs,
                chunks, chunk, array_job.c_str(), agg_job.c_str());
    if (!o.slurm.wait) {
        std::printf("  outputs: %s (sweep_summary.json once job %s has run)\n", dir.c_str(), agg_job.c_str());
        return 0;
    }
    if (!wait_for_jobs(array_job, agg_job, dir, n_runs, o.progress, stop)) {
        std::fprintf(stderr, "hilbench sweep: interrupted: jobs %s and %s cancelled; the finished runs keep their results\n",
                     array_job.c_str(), agg_job.c_str());
        return 1;
    }
    std::ifstream agg(dir + "/slurm/aggregate.out");
    std::ostringstream text;
    text << agg.rdbuf();
    std::fputs(text.str().c_str(), stdout);
    std::ifstream sf(dir + "/sweep_summary.json");
    try {
        return nlohmann::json::parse(sf).at("exit_code").get<int>();
    } catch (const std::exception&) {
        std::fprintf(stderr, "hilbench sweep: the aggregation job %s wrote no sweep_summary.json (%s/slurm/aggregate.out)\n",
                     agg_job.c_str(), dir.c_str());
        return 3;
    }
}

}  // namespace hilbench::bench
