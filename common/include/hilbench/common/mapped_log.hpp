#pragma once
// An append-only log file written through a shared memory mapping, so that
// writing a line costs a memcpy and no system call (issue #16: the per-period
// fflush of signals.csv and bus.log was 14 % of an in-process period).
//
// Nothing a killed writer finished is lost: bytes stored into a MAP_SHARED
// file mapping are in the page cache at once and survive a SIGKILL of the
// writer. What a SIGKILL would leave wrong is the file's length: the file is
// grown ahead in chunks, so its tail would be zero padding. A keeper process
// (forked once, before the first log is opened) holds the other end of a
// pipe; when the writer dies, however it dies, the pipe reads EOF and the
// keeper cuts every open log back to the length last committed, then exits.
// commit() is one atomic store into memory shared with the keeper, so a log
// ends on the last line the writer had committed: whole lines only.
//
// Without a keeper (fork refused), on a file system that cannot map the file
// (9p without a page cache), or with HILBENCH_LOG_IO=flush, the log is
// written with write(2) at every commit, the way it was before.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace hilbench::mapped_log {

enum class Io : std::uint8_t {
    kMapped,  // memcpy into a shared mapping, the keeper fixes the length
    kWrite,   // write(2) at every commit (the path before issue #16)
};

class Log {
public:
    // Creates the file (refuses an existing one unless overwrite). nullptr
    // and a message when it cannot.
    static std::unique_ptr<Log> create(const std::string& path, bool overwrite, std::string& error,
                                       Io io = default_io());
    ~Log();  // close()
    Log(const Log&) = delete;
    Log& operator=(const Log&) = delete;

    // Appends bytes; not visible as the file's length (to a killed run)
    // until commit(). False once the disk refused (full, I/O error): see
    // error().
    bool append(const char* data, std::size_t n);
    bool append(const std::string& s) { return append(s.data(), s.size()); }
    // Everything appended so far is part of the file even if the writer is
    // killed next. No system call on the mapped path.
    bool commit();
    // Commits, cuts the file to its length and closes it.
    bool close();
    [[nodiscard]] std::uint64_t size() const { return size_; }
    [[nodiscard]] Io io() const { return io_; }
    [[nodiscard]] const std::string& error() const { return error_; }

    // kMapped unless HILBENCH_LOG_IO=flush, or no keeper could be started.
    static Io default_io();

private:
    Log() = default;
    bool grow(std::uint64_t need);
    void populate(std::uint64_t need);  // make the pages up to need + kPopulate present
    void fall_back_to_write();
    bool fail(const std::string& what);

    Io io_ = Io::kWrite;
    int fd_ = -1;
    std::string path_;
    char* map_ = nullptr;
    std::uint64_t mapped_ = 0;     // bytes mapped (= the file's length on disk while open)
    std::uint64_t size_ = 0;       // bytes appended
    std::uint64_t written_ = 0;    // kWrite: bytes handed to write(2)
    std::uint64_t released_ = 0;   // kMapped: pages below this offset handed back (madvise)
    std::uint64_t populated_ = 0;  // kMapped: pages below this offset made present ahead of the stores
    bool populate_ok_ = true;      // false once the kernel refused MADV_POPULATE_WRITE
    std::string pending_;          // kWrite: appended, not yet written
    int slot_ = -1;                // the keeper's slot for this file
    std::string error_;
};

}  // namespace hilbench::mapped_log
