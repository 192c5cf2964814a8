#pragma once
// An append-only log file whose writer makes no system call per line.
//
// Three ways to write it (Io):
//  - kKeeper (default): the writer copies each line, or a binary record and
//    the function that formats it, into a ring in memory it shares with a
//    keeper process (forked once, before the first log is opened). The
//    keeper formats the records and writes the file with write(2), on the
//    machine's other core: a control period's signals.csv row and candump
//    lines cost the writer a memcpy each instead of their formatting
//    commit() publishes what was appended with one atomic
//    store; the keeper writes only what was committed, in order, so the
//    bytes of the file are those the writer would have produced itself,
//    whatever the scheduling. When the writer dies, however it dies, the
//    keeper's pipe reads EOF: it writes everything committed, then exits. So
//    a SIGKILLed writer loses nothing it had committed, as with kMapped. A
//    writer that exits normally (atexit) closes the pipe and waits for the
//    keeper: its files are complete when it has gone, and no keeper is left.
//  - kMapped: the writer formats and stores into a shared file mapping (a
//    memcpy, no system call); the file is grown ahead in chunks, and on the
//    writer's death the keeper cuts it back to the length last committed.
//  - kWrite: write(2) at every commit (kept to compare against).
//
// Without a keeper (fork refused), or on a file system that cannot map the
// file (kMapped; 9p without a page cache), a log is written with write(2).
// kKeeper falls back to kMapped when all of its rings are taken. The other
// two are chosen explicitly (set_default_io; `hilbench run --log-io`), to
// compare against.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "hilbench/common/enum_table.hpp"

namespace hilbench::mapped_log {

enum class Io : std::uint8_t {
    kKeeper,  // lines and records copied into a ring; the keeper formats and writes them
    kMapped,  // memcpy into a shared mapping, the keeper fixes the length
    kWrite,   // write(2) at every commit (kept to compare against)
};
inline constexpr EnumName<Io> kIoNames[] = {{Io::kKeeper, "keeper"}, {Io::kMapped, "mapped"}, {Io::kWrite, "write"}};

// Formats one record into out (at most cap bytes, cap >= kMaxFormatted) and
// returns the length written. Under kKeeper it runs in the keeper, a process
// forked (not exec'd) from the writer: it must be plain computation on the
// record's bytes, with no allocation, no locks and no I/O.
using Formatter = std::size_t (*)(const void* record, char* out, std::size_t cap);
inline constexpr std::size_t kMaxRecord = 512;      // bytes of one record
inline constexpr std::size_t kMaxFormatted = 2048;  // bytes a formatter may write for one record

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
    // Appends what `format` makes of the record's n bytes (n <= kMaxRecord):
    // formatted by the keeper (kKeeper), or here at once (kMapped, kWrite).
    bool append_record(Formatter format, const void* record, std::size_t n);
    // The same, for a record the caller writes where it will lie (no copy
    // of it on the writer's thread): under kKeeper, the place for its n
    // bytes in the ring, to be filled before the next call on this log; the
    // record counts as appended. nullptr on every other path, in a forked
    // copy of the writer, and once the log has failed: append_record then
    // does what it would have done.
    [[nodiscard]] void* record_space(Formatter format, std::size_t n);
    // Everything appended so far is part of the file even if the writer is
    // killed next. No system call on the mapped path.
    bool commit();
    // Commits, and returns once the file holds everything committed (kKeeper:
    // the keeper has written it), for a reader of the file during the run.
    bool sync();
    // Commits, cuts the file to its length and closes it (kKeeper: once the
    // keeper has written everything).
    bool close();
    // Bytes appended (kKeeper: the ring's bytes, records as copied, not as
    // formatted).
    [[nodiscard]] std::uint64_t size() const { return size_; }
    [[nodiscard]] Io io() const { return io_; }
    [[nodiscard]] const std::string& error() const { return error_; }

    // kKeeper unless set_default_io chose another, for the logs created after it.
    static Io default_io();
    static void set_default_io(Io io);

    // How soon the keeper looks again after a look that found records:
    // kPrompt 0.1 ms (a run's last sync then waits for little: at 1 kHz
    // about 0.3 ms against 2 ms), kFrugal 1 ms (ten times fewer wakes, for
    // sweep workers that take every CPU, where each wake preempts a run:
    // docs/performance.md). Idle, it naps up to 1 ms either way. For a
    // keeper started after the call (the first log a process opens).
    enum class Pace : std::uint8_t { kPrompt, kFrugal };
    static void set_keeper_pace(Pace p);

private:
    Log() = default;
    bool grow(std::uint64_t need);
    void populate(std::uint64_t need);  // make the pages up to need + kPopulate present
    void fall_back_to_write();
    // kKeeper: room for need bytes at the ring's head (waiting for the
    // keeper if it is full); false when the keeper has stopped draining.
    bool ring_room(std::uint64_t need);
    // kKeeper: waits for room, then stores a record (ring_store); true, and
    // nothing stored, in a forked copy of the writer.
    bool ring_put(std::uint32_t kind, Formatter format, const void* data, std::size_t n);
    // Writes a record's header at the ring's head (after a wrap mark when it
    // would not fit before the ring's end) and returns where its n bytes go.
    unsigned char* ring_claim(std::uint32_t kind, Formatter format, std::size_t n);
    void ring_store(std::uint32_t kind, Formatter format, const void* data, std::size_t n);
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
    int ring_ = -1;                // kKeeper: the ring this log writes to
    std::uint64_t ring_pos_ = 0;   // kKeeper: bytes put into the ring (published at commit)
    std::string error_;
};

}  // namespace hilbench::mapped_log
