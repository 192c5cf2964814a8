// mapped_log: what is committed is the file, to the byte, whether the writer
// closes it, is killed, or writes the old way.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "hilbench/common/mapped_log.hpp"

using hilbench::mapped_log::Io;
using hilbench::mapped_log::Log;

namespace {

std::string temp_path(const char* tag) {
    char tmpl[] = "/tmp/hilbench-mapped-log-XXXXXX";
    const char* dir = ::mkdtemp(tmpl);
    EXPECT_NE(dir, nullptr);
    return std::string(dir) + "/" + tag;
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

long file_size(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

std::string line(int i) { return "line " + std::to_string(i) + " of the log, with some width to it\n"; }

}  // namespace

TEST(MappedLog, ClosedLogIsExactlyWhatWasAppended) {
    for (const Io io : {Io::kMapped, Io::kWrite}) {
        const std::string path = temp_path("a.log");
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
    const std::string path = temp_path("big.log");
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
    const std::string path = temp_path("x.log");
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
    const std::string path = temp_path("killed.log");
    std::string want;
    for (int i = 0; i < 500; ++i) want += line(i);
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        std::string error;
        auto log = Log::create(path, false, error, Io::kMapped);
        if (!log) ::_exit(3);
        for (int i = 0; i < 500; ++i) log->append(line(i));
        log->commit();
        log->append("a line never committed\n", 23);
        char c = log->io() == Io::kMapped ? 'm' : 'w';
        (void)::write(ready[1], &c, 1);
        ::pause();  // killed here
        ::_exit(4);
    }
    ::close(ready[1]);
    char c = 0;
    ASSERT_EQ(::read(ready[0], &c, 1), 1) << "the writer could not create its log";
    if (c == 'm') {
        EXPECT_GE(file_size(path), 4L << 20);  // grown ahead while it runs
    } else {
        std::printf("this file system cannot map the log: the write(2) fallback was tested\n");
    }
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFSIGNALED(st));
    // The keeper acts when its pipe reads EOF, a moment after the kill.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (file_size(path) != static_cast<long>(want.size()) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_EQ(slurp(path), want);
}
