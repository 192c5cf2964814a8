// Clocks, child processes, output folders and percentiles.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "hilbench/common/run_dir.hpp"
#include "hilbench/common/stats.hpp"
#include "hilbench/testing/temp_dir.hpp"

using namespace hilbench;

TEST(Stats, NearestRankPercentile) {
    std::vector<double> v;
    for (int i = 100; i >= 1; --i) v.push_back(i);  // unsorted on purpose
    EXPECT_DOUBLE_EQ(stats::percentile(v, 0.5), 50);
    EXPECT_DOUBLE_EQ(stats::percentile(v, 0.99), 99);
    EXPECT_DOUBLE_EQ(stats::percentile(v, 1.0), 100);
    EXPECT_DOUBLE_EQ(stats::percentile({7}, 0.999), 7);
    EXPECT_DOUBLE_EQ(stats::percentile({}, 0.5), 0);
}

TEST(Clock, MonotonicDoesNotGoBack) {
    const auto a = clock::monotonic_ns();
    const auto b = clock::monotonic_ns();
    EXPECT_LE(a, b);
    EXPECT_GT(clock::realtime_ns(), 1'600'000'000LL * 1'000'000'000LL);  // after 2020: the wall clock
}

TEST(Process, SpawnExitStatusAndOutputFile) {
    const hilbench::testing::TempDir tmp("hil-proc");
    const std::string& dir = tmp.path;
    const auto r = process::spawn({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, dir + "/log.txt");
    ASSERT_GT(r.pid, 0);
    const int st = process::wait_for(r.pid);
    EXPECT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 3);
    std::ifstream in(dir + "/log.txt");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, "out\nerr\n");
    const auto missing = process::spawn({"/nonexistent/program"});
    EXPECT_EQ(missing.pid, -1);
    EXPECT_NE(missing.error, 0);
}

TEST(Process, StopEndsAChildThatIgnoresSigterm) {
    // exec: the shell becomes the sleep (an ignored signal stays ignored
    // across exec), so SIGKILL ends it. A sleep forked by the shell would
    // outlive it holding ctest's output pipe, and ctest waited its 30 s.
    const auto r = process::spawn({"/bin/sh", "-c", "trap '' TERM; exec sleep 30"});
    ASSERT_GT(r.pid, 0);
    process::stop(r.pid, 0.2);  // SIGTERM ignored: SIGKILL after the grace time, and reaped
    int st = 0;
    EXPECT_FALSE(process::exited(r.pid, st));  // already reaped: nothing left to wait for
}

// The sweep's wait (process::wait_any_exit): it returns when the first of
// its children ends, not at its timeout and not when the last ends, and it
// reaps nothing (exited() does). The long child is a FIFO read that only
// this test ends, so "still running" is not a matter of timing.
TEST(Process, WaitAnyExitReturnsWhenTheFirstChildEnds) {
    const hilbench::testing::TempDir tmp("hil-wait");
    const std::string& dir = tmp.path;
    const std::string fifo = dir + "/hold";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const auto held = process::spawn({"/bin/sh", "-c", "read x < " + fifo});
    const auto quick = process::spawn({"/bin/true"});
    ASSERT_GT(held.pid, 0);
    ASSERT_GT(quick.pid, 0);
    process::wait_any_exit({held.pid, quick.pid}, 3600.0);  // a stuck wait would be ctest's timeout
    int st = 0;
    EXPECT_TRUE(process::exited(quick.pid, st));
    EXPECT_FALSE(process::exited(held.pid, st));
    std::system(("echo go > " + fifo).c_str());
    EXPECT_EQ(WEXITSTATUS(process::wait_for(held.pid)), 0);
}

// The sweep's pooled workers: what the parent writes is the child's stdin,
// what the child prints comes back; the child starts with SIGPIPE at its
// default although the parent ignores it (a `hilbench run` in a worker
// must see the signals a `hilbench run` of its own would); closing the
// parent's end is the child's EOF.
TEST(Process, SpawnPipedTalksBothWaysAndResetsSigpipe) {
    struct sigaction ign {}, old {};
    ign.sa_handler = SIG_IGN;
    ASSERT_EQ(::sigaction(SIGPIPE, &ign, &old), 0);
    // SigIgn's bit 12 is SIGPIPE (13); the child prints it, then echoes its stdin.
    auto c = process::spawn_piped(
        {"/bin/sh", "-c", "m=$(sed -n 's/^SigIgn:[[:space:]]*//p' /proc/self/status); echo $(( 0x$m >> 12 & 1 )); cat"});
    ::sigaction(SIGPIPE, &old, nullptr);
    ASSERT_GT(c.pid, 0);
    ASSERT_GE(c.to_child, 0);
    ASSERT_GE(c.from_child, 0);
    const std::string line = "job\tone\n";
    ASSERT_EQ(::write(c.to_child, line.data(), line.size()), static_cast<ssize_t>(line.size()));
    ::close(c.to_child);  // EOF: cat ends, then the shell
    std::string got;
    char buf[256];
    for (ssize_t n; (n = ::read(c.from_child, buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
    ::close(c.from_child);
    EXPECT_EQ(got, "0\n" + line);
    const int st = process::wait_for(c.pid);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

TEST(RunDir, HoldsRunAndCreate) {
    const hilbench::testing::TempDir tmp("hil-rundir");
    const std::string& dir = tmp.path;
    const char* markers[] = {"summary.json", "signals.csv", nullptr};
    EXPECT_FALSE(run_dir::holds_run(dir, markers));
    std::ofstream(dir + "/signals.csv") << "t_s\n";
    EXPECT_TRUE(run_dir::holds_run(dir, markers));
    std::string err;
    EXPECT_TRUE(run_dir::create(dir + "/a/b", err, "plots")) << err;
    EXPECT_EQ(::access((dir + "/a/b/plots").c_str(), F_OK), 0);
    EXPECT_FALSE(run_dir::create(dir + "/signals.csv", err));
    EXPECT_NE(err.find("not a directory"), std::string::npos);
    const std::string name = run_dir::default_name("demo");
    EXPECT_EQ(name.rfind("out/demo-", 0), 0u);
    EXPECT_EQ(name.size(), std::string("out/demo-20261215-001500").size());
}
