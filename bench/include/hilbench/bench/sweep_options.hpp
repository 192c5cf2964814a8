#pragma once
// How a sweep runs: its engine, its workers and interfaces, and Slurm's
// options (sweep.hpp runs it).
#include <string>
#include <vector>

#include "hilbench/common/enum_table.hpp"

namespace hilbench::bench {

// --engine slurm: where and how the chunks run (campaigns, docs/campaigns.md).
struct SlurmOptions {
    std::string partition;                 // sbatch --partition ("": the cluster's default)
    std::string time_limit;                // sbatch --time, per chunk ("": the partition's)
    int cpus_per_task = 2;                 // sbatch --cpus-per-task, and the chunk's workers
    std::string licenses;                  // sbatch --licenses, e.g. board:1 for runs that need the one board
    std::vector<std::string> sbatch_args;  // more sbatch options, as given
    long chunk_size = 0;                   // runs per array task; 0: chosen (at least 10, the array within MaxArraySize)
    bool wait = true;                      // false: submit, print the job ids, return
};

enum class SweepEngine { kLocal, kSlurm };
inline constexpr EnumName<SweepEngine> kSweepEngineNames[] = {{SweepEngine::kLocal, "local"}, {SweepEngine::kSlurm, "slurm"}};

struct SweepOptions {
    SweepEngine engine = SweepEngine::kLocal;
    SlurmOptions slurm;
    bool keep_all = false;  // a campaign: every run keeps its full outputs, not only the failing ones
    std::string out_dir;
    std::vector<std::string> ifaces{"virtual"};  // one per worker; "virtual" may repeat
    int workers = 1;
    std::string hilbench_exe;  // this program: its `sweep-worker`s, or a `run` per grid point
    // true: one `hilbench sweep-worker` process per worker runs its share of
    // the runs one after another; false: a `hilbench run` process per run
    // (slower, kept for the comparison in `hilbench perf`).
    bool pool = true;
    bool progress = true;
};

}  // namespace hilbench::bench
