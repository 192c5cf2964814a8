// mapped_log: what is committed is the file, to the byte, whether the writer
// closes it, is killed, or writes the old way.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string_view>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "hilbench/common/mapped_log.hpp"
#include "hilbench/testing/temp_dir.hpp"

using hilbench::mapped_log::Io;
using hilbench::mapped_log::Log;

namespace {

using hilbench::testing::slurp;

long file_size(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

std::string line(int i) { return "line " + std::to_string(i) + " of the log, with some width to it\n"; }

// A binary record and its formatter (mapped_log::Formatter): what the
// bench's rows and frames are to their logs. The expected text is made with
// snprintf, not with this formatter.
struct TestRecord {
    int index;
    double value;
    char tag[40];
};
std::size_t format_test_record(const void* rec, char* out, std::size_t cap) {
    TestRecord r;
    std::memcpy(&r, rec, sizeof r);
    // The formatter's own digits, by hand (no stdio in the keeper).
    std::size_t k = 0;
    const char head[] = "record ";
    for (const char c : std::string_view(head)) out[k++] = c;
    char digits[16];
    int n = 0;
    unsigned v = static_cast<unsigned>(r.index);
    do {
        digits[n++] = static_cast<char>('0' + v % 10);
        v /= 10;
    } while (v != 0);
    while (n > 0) out[k++] = digits[--n];
    out[k++] = ' ';
    for (std::size_t i = 0; i < sizeof r.tag && r.tag[i] != 0 && k + 2 < cap; ++i) out[k++] = r.tag[i];
    out[k++] = '\n';
    return k;
}
TestRecord record(int i) {
    TestRecord r{};
    r.index = i;
    r.value = 0.5 * i;
    std::snprintf(r.tag, sizeof r.tag, "tag-%d%s", i * 7, i % 3 == 0 ? "-long-and-longer" : "");
    return r;
}
std::string record_text(int i) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "record %d %s\n", i, record(i).tag);
    return buf;
}

// Forks a writer and SIGKILLs it once it has written. `write` runs in the
// child: it creates and fills the log and returns the path the log took
// ('k' keeper, 'm' mapping, 'w' write(2); 0 if it could not create it).
// `before_kill` sees that letter in the parent while the writer still
// lives. Returns the letter once the writer is reaped and the file has
// want_size bytes (or after 10 s: the keeper acts when its pipe reads EOF, a
// moment after the kill).
char kill_writer(const std::string& path, std::size_t want_size, const std::function<char()>& write,
                 const std::function<void(char)>& before_kill = {}) {
    int ready[2];
    EXPECT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    EXPECT_GE(pid, 0);
    if (pid == 0) {
        const char c = write();
        if (c == 0) ::_exit(3);
        (void)::write(ready[1], &c, 1);
        ::pause();  // killed here
        ::_exit(4);
    }
    ::close(ready[1]);
    char c = 0;
    EXPECT_EQ(::read(ready[0], &c, 1), 1) << "the writer could not create its log";
    ::close(ready[0]);
    if (before_kill) before_kill(c);
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFSIGNALED(st));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (file_size(path) != static_cast<long>(want_size) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return c;
}

}  // namespace

TEST(MappedLog, ClosedLogIsExactlyWhatWasAppended) {
    for (const Io io : {Io::kKeeper, Io::kMapped, Io::kWrite}) {
        const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/a.log";
        std::string error;
        auto log = Log::create(path, false, error, io);
        ASSERT_TRUE(log) << error;
        EXPECT_EQ(log->io(), io);
        std::string want;
        for (int i = 0; i < 1000; ++i) {
            ASSERT_TRUE(log->append(line(i)));
            want += line(i);
            if (i % 7 == 0) {
                ASSERT_TRUE(log->commit());
            }
        }
        EXPECT_EQ(log->size(), want.size());
        ASSERT_TRUE(log->close()) << log->error();
        EXPECT_EQ(slurp(path), want);  // no padding of the chunk ahead
    }
}

TEST(MappedLog, GrowsPastItsFirstChunk) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/big.log";
    std::string error;
    auto log = Log::create(path, false, error, Io::kMapped);
    ASSERT_TRUE(log) << error;
    const std::string block(1000, 'x');
    std::uint64_t n = 0;
    for (int i = 0; i < 10000; ++i) {  // 10 MB: past the 4 MiB and 8 MiB mappings
        ASSERT_TRUE(log->append(block));
        n += block.size();
    }
    ASSERT_TRUE(log->append("end\n", 4));
    ASSERT_TRUE(log->close());
    EXPECT_EQ(file_size(path), static_cast<long>(n + 4));
    EXPECT_EQ(slurp(path).substr(n), "end\n");
}

TEST(MappedLog, RefusesAnExistingFileUnlessOverwriting) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/x.log";
    std::ofstream(path) << "old\n";
    std::string error;
    EXPECT_FALSE(Log::create(path, false, error));
    EXPECT_NE(error.find(path), std::string::npos) << error;
    auto log = Log::create(path, true, error);
    ASSERT_TRUE(log);
    log->append("new\n", 4);
    log->close();
    EXPECT_EQ(slurp(path), "new\n");
}

// The writer SIGKILLed with committed lines, uncommitted ones after them, and
// the file grown 4 MiB ahead: the keeper cuts it to the committed length.
// Where the file system cannot map the file (9p in the CI VM), the log has
// fallen back to write(2) and the same must hold without a keeper.
TEST(MappedLog, KilledWriterLeavesExactlyTheCommittedLines) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/killed.log";
    std::string want;
    for (int i = 0; i < 500; ++i) want += line(i);
    const auto write = [&]() -> char {
        std::string error;
        auto log = Log::create(path, false, error, Io::kMapped);
        if (!log) return 0;
        for (int i = 0; i < 500; ++i) log->append(line(i));
        log->commit();
        log->append("a line never committed\n", 23);
        const char c = log->io() == Io::kMapped ? 'm' : 'w';
        (void)log.release();  // still open when the writer is killed
        return c;
    };
    kill_writer(path, want.size(), write, [&](char c) {
        if (c == 'm') {
            EXPECT_GE(file_size(path), 4L << 20);  // grown ahead while it runs
        } else {
            std::printf("this file system cannot map the log: the write(2) fallback was tested\n");
        }
    });
    EXPECT_EQ(slurp(path), want);
}

// Records and lines in any order, on every path: the file is what the
// formatter makes of each record, in the order appended. 60 000 records are
// about 3 MB of ring: kKeeper's 1 MiB ring wraps about four times, with the
// writer waiting for the keeper when it is full.
TEST(MappedLog, RecordsAreFormattedInOrderOnEveryPath) {
    for (const Io io : {Io::kKeeper, Io::kMapped, Io::kWrite}) {
        const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/records.log";
        std::string error;
        auto log = Log::create(path, false, error, io);
        ASSERT_TRUE(log) << error;
        EXPECT_EQ(log->io(), io);
        std::string want;
        for (int i = 0; i < 60000; ++i) {
            if (i % 1000 == 0) {
                ASSERT_TRUE(log->append(line(i)));
                want += line(i);
            }
            const TestRecord r = record(i);
            ASSERT_TRUE(log->append_record(&format_test_record, &r, sizeof r)) << log->error();
            want += record_text(i);
            if (i % 9 == 0) {
                ASSERT_TRUE(log->commit()) << log->error();
            }
        }
        ASSERT_TRUE(log->close()) << log->error();
        EXPECT_EQ(slurp(path), want) << static_cast<int>(io);
    }
}

// sync() returns once the file holds everything committed: a reader during
// the run (the bench replaying bus.log to a restarted controller) reads it all.
TEST(MappedLog, SyncPutsEverythingCommittedInTheFile) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/sync.log";
    std::string error;
    auto log = Log::create(path, false, error, Io::kKeeper);
    ASSERT_TRUE(log) << error;
    ASSERT_EQ(log->io(), Io::kKeeper);
    std::string want;
    for (int round = 0; round < 5; ++round) {
        for (int i = 0; i < 200; ++i) {
            const TestRecord r = record(round * 200 + i);
            ASSERT_TRUE(log->append_record(&format_test_record, &r, sizeof r));
            want += record_text(round * 200 + i);
        }
        ASSERT_TRUE(log->sync()) << log->error();
        EXPECT_EQ(slurp(path), want) << "round " << round;
    }
    ASSERT_TRUE(log->close());
}

// A file the keeper cannot write: the writer's next commit, sync or close
// fails with the system's reason, and nothing waits for ever.
TEST(MappedLog, AKeeperWriteErrorReachesTheWriter) {
    std::string error;
    auto log = Log::create("/dev/full", true, error, Io::kKeeper);
    ASSERT_TRUE(log) << error;
    ASSERT_EQ(log->io(), Io::kKeeper);
    const TestRecord r = record(1);
    ASSERT_TRUE(log->append_record(&format_test_record, &r, sizeof r));
    EXPECT_FALSE(log->sync());
    EXPECT_NE(log->error().find("No space left on device"), std::string::npos) << log->error();
    EXPECT_NE(log->error().find("/dev/full"), std::string::npos) << log->error();
    EXPECT_FALSE(log->commit());
    EXPECT_FALSE(log->close());
}

// The writer SIGKILLed with records committed and one appended after them:
// the keeper, which outlives it, formats and writes every committed record
// and nothing else.
TEST(MappedLog, KilledWriterKeepsEveryCommittedRecord) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/killed-records.log";
    std::string want;
    for (int i = 0; i < 20000; ++i) want += record_text(i);
    const auto write = [&]() -> char {
        std::string error;
        auto log = Log::create(path, false, error, Io::kKeeper);
        if (!log) return 0;
        for (int i = 0; i < 20000; ++i) {
            const TestRecord r = record(i);
            log->append_record(&format_test_record, &r, sizeof r);
            if (i % 100 == 99) log->commit();
        }
        const TestRecord late = record(999999);
        log->append_record(&format_test_record, &late, sizeof late);  // never committed
        const char c = log->io() == Io::kKeeper ? 'k' : 'o';
        (void)log.release();  // still open (the keeper perhaps still formatting) when the writer is killed
        return c;
    };
    EXPECT_EQ(kill_writer(path, want.size(), write), 'k');
    EXPECT_EQ(slurp(path), want);
}

// Logs opened and closed over and over from two threads (a calibration's
// runs in one process): the eight rings are taken and freed again and
// again, each closing writer frees its ring only once it has seen it
// drained, and every file is whole and every close succeeds.
TEST(MappedLog, LogsOpenedAndClosedFromTwoThreadsKeepTheirOwnRings) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string dir = tmp.path + "/two-threads";
    ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
    std::string want;
    for (int i = 0; i < 300; ++i) want += record_text(i);
    auto writer = [&](int who, int* failures) {
        for (int round = 0; round < 40; ++round) {
            const std::string path = dir + "/" + std::to_string(who) + "-" + std::to_string(round) + ".log";
            std::string error;
            auto log = Log::create(path, false, error, Io::kKeeper);
            if (!log) {
                ++*failures;
                continue;
            }
            for (int i = 0; i < 300; ++i) {
                const TestRecord r = record(i);
                log->append_record(&format_test_record, &r, sizeof r);
                if (i % 10 == 9) log->commit();
            }
            if (!log->close() || slurp(path) != want) ++*failures;
        }
    };
    int failures_a = 0;
    int failures_b = 0;
    std::thread a(writer, 0, &failures_a);
    std::thread b(writer, 1, &failures_b);
    a.join();
    b.join();
    EXPECT_EQ(failures_a, 0);
    EXPECT_EQ(failures_b, 0);
}

// A writer that exits normally leaves no keeper behind it: at exit it
// closes the keeper's pipe and waits for it, so the file is complete when
// the writer has gone. A child process is made a subreaper and forks the
// writer; a keeper that outlived the writer would be reparented to that
// child, which would then have a child left to wait for.
TEST(MappedLog, AWriterThatExitsLeavesNoKeeperBehind) {
    const hilbench::testing::TempDir tmp("hil-mapped-log");
    const std::string path = tmp.path + "/exit.log";
    const pid_t reaper = ::fork();
    ASSERT_GE(reaper, 0);
    if (reaper == 0) {
        if (::prctl(PR_SET_CHILD_SUBREAPER, 1) != 0) ::_exit(20);
        const pid_t writer = ::fork();
        if (writer < 0) ::_exit(21);
        if (writer == 0) {
            std::string err;
            auto log = Log::create(path, false, err, Io::kKeeper);
            if (!log || log->io() != Io::kKeeper) ::_exit(22);
            log->append("committed\n");
            log->commit();
            (void)log.release();  // not closed: the exit itself must see the line written
            std::exit(0);
        }
        int st = 0;
        if (::waitpid(writer, &st, 0) != writer || !WIFEXITED(st) || WEXITSTATUS(st) != 0) ::_exit(23);
        // Nothing else may be left to wait for: the keeper was the writer's.
        if (::waitpid(-1, nullptr, WNOHANG) != -1 || errno != ECHILD) ::_exit(24);
        ::_exit(slurp(path) == "committed\n" ? 0 : 25);
    }
    int st = 0;
    ASSERT_EQ(::waitpid(reaper, &st, 0), reaper);
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 0) << "20-23: set-up; 24: a keeper outlived its writer; 25: the file was not complete";
}
