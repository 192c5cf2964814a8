#include "hilbench/common/mapped_log.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>

namespace hilbench::mapped_log {

namespace {

constexpr std::uint64_t kChunk = 4u << 20;  // the file grows ahead by 4 MiB: one fallocate + mremap per 4 MiB
// Pages written are handed back every 1 MiB (MADV_DONTNEED: on a shared file
// mapping the dirty pages stay in the page cache and are written back), so
// the process's RSS does not grow with the length of the run.
constexpr std::uint64_t kRelease = 1u << 20;
// Pages ahead of the writer are made present 256 KiB at a time
// (MADV_POPULATE_WRITE, Linux 5.14): a first store to each page of a shared
// file mapping is otherwise a page fault, and on this machine kind (a
// paravirtualised guest) those faults were a tenth of an in-process run's
// time (perf record, table1_proposed flown for 600 s).
constexpr std::uint64_t kPopulate = 256u << 10;
constexpr int kSlots = 64;                  // logs open at once in one process (a sweep's workers included)
constexpr std::size_t kPathMax = 4000;

// Shared with the keeper. A slot is taken (state 1) only once its path is
// written, and freed (0) only once its file has its final length.
struct Slot {
    std::atomic<std::uint32_t> state;
    std::atomic<std::uint64_t> committed;
    char path[kPathMax];
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the keeper reads the lengths lock-free");

// kKeeper: one ring per open log, single writer (the log's), single reader
// (the keeper). Positions count bytes since the log was opened; a record
// sits at position % kRingBytes and never wraps: the bytes before the end
// are skipped (a wrap record, or fewer than a header).
constexpr int kRings = 8;                          // kKeeper logs open at once; more fall back to kMapped
constexpr std::uint64_t kRingBytes = 1u << 20;     // about 1 700 periods of a 125 Hz run's two logs
constexpr std::uint32_t kRecordBytes = 0, kRecordFormatted = 1, kRecordWrap = 2;
struct RecordHeader {
    std::uint32_t length;  // payload bytes
    std::uint32_t kind;    // kRecord*
    Formatter format;      // kRecordFormatted: the same address in the keeper (a fork, not an exec)
};
constexpr std::uint64_t kHeaderBytes = sizeof(RecordHeader);
static_assert(kHeaderBytes == 16 && kRingBytes % 8 == 0);
constexpr std::uint64_t round8(std::uint64_t n) { return (n + 7) / 8 * 8; }

struct Ring {
    std::atomic<std::uint64_t> head;   // bytes committed by the writer
    std::atomic<std::uint64_t> tail;   // bytes the keeper has formatted and written
    // 0 free, 1 open, 2 closed by the writer, 3 drained by the keeper (the
    // writer, which waits for 3, frees it: a ring freed by the keeper could
    // be taken by another log before the closing writer saw it drained).
    std::atomic<std::uint32_t> state;
    std::atomic<std::int32_t> error;   // errno of the keeper's failed open or write; 0 if none
    std::atomic<std::uint32_t> slot;   // the file's slot (its path)
    alignas(4096) unsigned char data[kRingBytes];  // page-aligned: madvise below
};

struct Shared {
    Slot slots[kSlots];
    Ring rings[kRings];
};

struct Keeper {
    Slot* slots = nullptr;
    Ring* rings = nullptr;
    bool running = false;
    pid_t pid = -1;     // the keeper, this process's child
    int write_fd = -1;  // the bench's end of the keeper's pipe: closed when it dies; a byte wakes the keeper
    std::mutex mu;  // slot allocation (sweep workers open logs from several threads)
    // Rings whose pages this process has made present (below): a pooled
    // sweep worker opens two logs a run, and populating a present megabyte
    // again still walks its page table (1.6 % of a 100-run sweep).
    bool populated[kRings] = {};
};

Keeper& keeper() {
    static Keeper k;
    return k;
}

void wake_keeper() {
    const int fd = keeper().write_fd;
    if (fd < 0) return;
    const char b = 0;
    const int saved = errno;
    (void)!::write(fd, &b, 1);  // non-blocking: a full pipe already wakes it
    errno = saved;
}

// The keeper's side of one ring.
struct KeeperFile {
    int fd = -1;
    std::uint64_t written = 0;
};

void keeper_write(Ring& r, KeeperFile& f, const char* buf, std::size_t n) {
    if (n == 0 || f.fd < 0 || r.error.load(std::memory_order_relaxed) != 0) return;
    std::size_t off = 0;
    while (off < n) {
        const ssize_t w = ::write(f.fd, buf + off, n - off);
        if (w < 0) {
            if (errno == EINTR) continue;
            r.error.store(errno, std::memory_order_release);  // the writer's next commit reports it
            return;
        }
        off += static_cast<std::size_t>(w);
    }
    f.written += n;
}

// Formats and writes what the ring's writer has committed; true when there
// was any. After an error the records are still consumed (and dropped), so
// the writer never waits on a file that cannot be written; it fails at its
// next commit instead.
bool drain(Shared* sh, int i, KeeperFile& f, bool writer_gone) {
    Ring& r = sh->rings[i];
    const std::uint32_t st = r.state.load(std::memory_order_acquire);
    if (st != 1 && st != 2) return false;
    const std::uint32_t slot = r.slot.load(std::memory_order_relaxed);
    if (f.fd < 0 && r.error.load(std::memory_order_relaxed) == 0) {
        f.fd = ::open(sh->slots[slot].path, O_WRONLY | O_CLOEXEC);
        f.written = 0;
        if (f.fd < 0) r.error.store(errno, std::memory_order_release);
    }
    // The head is read after the state: a ring seen closed has its final head.
    const std::uint64_t head = r.head.load(std::memory_order_acquire);
    const std::uint64_t tail0 = r.tail.load(std::memory_order_relaxed);
    std::uint64_t p = tail0;
    static char buf[64 * 1024];  // the keeper is single-threaded
    std::size_t used = 0;
    while (p < head) {
        const std::uint64_t off = p % kRingBytes;
        if (kRingBytes - off < kHeaderBytes) {
            p += kRingBytes - off;
            continue;
        }
        RecordHeader h{};
        std::memcpy(&h, r.data + off, sizeof h);
        if (h.kind == kRecordWrap) {
            p += kRingBytes - off;
            continue;
        }
        if (used + kMaxFormatted > sizeof buf) {
            keeper_write(r, f, buf, used);
            used = 0;
        }
        const unsigned char* payload = r.data + off + kHeaderBytes;
        if (h.kind == kRecordBytes) {
            std::memcpy(buf + used, payload, h.length);  // at most kMaxFormatted (Log::append splits)
            used += h.length;
        } else {
            used += h.format(payload, buf + used, kMaxFormatted);
        }
        p += kHeaderBytes + round8(h.length);
    }
    keeper_write(r, f, buf, used);
    sh->slots[slot].committed.store(f.written, std::memory_order_release);
    r.tail.store(p, std::memory_order_release);
    const bool found = p != tail0;
    if ((st == 2 || writer_gone) && p == head) {
        if (f.fd >= 0) ::close(f.fd);
        f.fd = -1;
        r.state.store(3, std::memory_order_release);
    }
    return found;
}

// The keeper's naps between looks while a ring is open (keeper_main): after
// a look that found records, then doubling up to the longest while it finds
// none. The shortest is set_keeper_pace's, read by the keeper when forked.
constexpr long kNapPrompt_ns = 100'000;
constexpr long kNapMax_ns = 1'000'000;
std::atomic<long> g_nap_after_records_ns{kNapPrompt_ns};

// Runs in the forked child: only async-signal-safe calls from here on (and
// the formatters, which are plain computation).
[[noreturn]] void keeper_main(int read_fd, Shared* sh) {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    // A Ctrl-C or a TERM for the run's process group is the bench's to act
    // on; the keeper outlives it and exits when the bench is gone.
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT}) ::sigaction(sig, &ign, nullptr);
    // Hold nothing of the bench's: no sockets, no terminal, no pipes that a
    // caller waits on for EOF.
    for (int fd = 0; fd < 1024; ++fd) {
        if (fd != read_fd) ::close(fd);
    }
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
        ::dup2(null, 0);
        ::dup2(null, 1);
        ::dup2(null, 2);
        if (null > 2) ::close(null);
    }
    KeeperFile files[kRings];
    bool gone = false;
    const long nap_after_records_ns = g_nap_after_records_ns.load(std::memory_order_relaxed);
    long nap_ns = kNapMax_ns;
    while (!gone) {
        bool active = false;
        for (int i = 0; i < kRings; ++i) {
            const std::uint32_t st = sh->rings[i].state.load(std::memory_order_acquire);
            active = active || st == 1 || st == 2;
        }
        // While a ring is open the keeper looks again after a nap: 0.1 ms
        // after a look that found records (Pace::kPrompt: a fast lockstep
        // run commits continuously, and what is left at its end is what its
        // last sync waits for: about 2 ms at 1 kHz with 1 ms naps,
        // docs/performance.md), doubling to 1 ms while it finds none (a
        // realtime run; about 0.5 % of a core). The writer also wakes it at
        // once when it waits on it (sync, close, a full ring). With no ring
        // open it sleeps until a byte or EOF.
        pollfd pfd{read_fd, POLLIN, 0};
        const timespec nap{0, nap_ns};
        const int rc = ::ppoll(&pfd, 1, active ? &nap : nullptr, nullptr);
        if (rc > 0) {
            char b[256];
            const ssize_t n = ::read(read_fd, b, sizeof b);
            if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) gone = true;  // the bench is gone
        }
        bool found = false;
        for (int i = 0; i < kRings; ++i) found = drain(sh, i, files[i], false) || found;
        nap_ns = found ? nap_after_records_ns : std::min(2 * nap_ns, kNapMax_ns);
    }
    // Everything the writers committed is in the rings: write it out.
    for (int i = 0; i < kRings; ++i) (void)drain(sh, i, files[i], true);
    for (int i = 0; i < kSlots; ++i) {
        if (sh->slots[i].state.load(std::memory_order_acquire) != 1) continue;
        const int fd = ::open(sh->slots[i].path, O_WRONLY | O_CLOEXEC);
        if (fd < 0) continue;
        // Cut the zero padding of the chunk ahead (kMapped): the file ends
        // on the last committed line. A kKeeper file is already that long.
        (void)::ftruncate(fd, static_cast<off_t>(sh->slots[i].committed.load(std::memory_order_acquire)));
        ::close(fd);
    }
    ::_exit(0);
}

// At a normal exit (atexit): the keeper is told, by its pipe closing, and
// waited for, up to kReapWait_s. What the logs committed is then in their
// files once the process has gone, and no keeper is left behind it as an
// orphan (which an init that reaps late, as on our CI machines, showed as a
// zombie per run). A killed process skips this: its keeper outlives it and
// writes what it had committed.
constexpr int kReapWait_s = 5;
void reap_keeper_at_exit() {
    Keeper& k = keeper();
    if (!k.running || k.pid <= 0) return;  // none, or a forked copy (atfork below)
    if (k.write_fd >= 0) ::close(k.write_fd);
    k.write_fd = -1;
    const timespec nap{0, 200'000};
    for (int i = 0; i < kReapWait_s * 5000; ++i) {
        const pid_t r = ::waitpid(k.pid, nullptr, WNOHANG);
        if (r == k.pid || (r < 0 && errno != EINTR)) break;  // gone (ECHILD: reaped elsewhere)
        ::nanosleep(&nap, nullptr);
    }
    k.running = false;
    k.pid = -1;
}

bool start_keeper() {
    Keeper& k = keeper();
    if (k.running) return true;
    void* mem = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) return false;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) {
        ::munmap(mem, sizeof(Shared));
        return false;
    }
    auto* sh = static_cast<Shared*>(mem);  // zero-filled: every slot and ring free
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        ::munmap(mem, sizeof(Shared));
        return false;
    }
    if (pid == 0) keeper_main(fds[0], sh);
    // The bench keeps the write end (close-on-exec, so a spawned node does
    // not hold it): its end closes when it dies, and a byte written to it
    // wakes the keeper.
    ::close(fds[0]);
    k.slots = sh->slots;
    k.rings = sh->rings;
    for (bool& p : k.populated) p = false;
    k.running = true;
    k.pid = pid;
    k.write_fd = fds[1];
    // A process forked from this one (and not exec'd) must not hold the pipe:
    // the keeper would then wait for it too. It starts a keeper of its own
    // if it opens logs; the logs it inherited stop committing.
    static bool registered = false;
    if (!registered) {
        registered = true;
        ::pthread_atfork(nullptr, nullptr, [] {
            Keeper& kc = keeper();
            if (kc.write_fd >= 0) ::close(kc.write_fd);
            kc.write_fd = -1;
            kc.slots = nullptr;
            kc.rings = nullptr;
            kc.running = false;
            kc.pid = -1;
        });
        std::atexit(reap_keeper_at_exit);
    }
    return true;
}

// Waits (sleeping, waking the keeper) until done(); false when the keeper
// makes no progress for kStall: it has died or stopped.
template <class Done>
bool wait_for_keeper(const Ring& r, Done done) {
    constexpr double kStall_s = 10.0;
    std::uint64_t last_tail = r.tail.load(std::memory_order_acquire);
    timespec since{};
    ::clock_gettime(CLOCK_MONOTONIC, &since);
    while (!done()) {
        wake_keeper();
        const timespec nap{0, 20'000};
        ::nanosleep(&nap, nullptr);
        const std::uint64_t t = r.tail.load(std::memory_order_acquire);
        timespec now{};
        ::clock_gettime(CLOCK_MONOTONIC, &now);
        if (t != last_tail) {
            last_tail = t;
            since = now;
        } else if (static_cast<double>(now.tv_sec - since.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - since.tv_nsec) >
                   kStall_s) {
            return false;
        }
    }
    return true;
}

}  // namespace

namespace {
std::atomic<Io> g_default_io{Io::kKeeper};
}  // namespace

Io Log::default_io() { return g_default_io.load(std::memory_order_relaxed); }

void Log::set_default_io(Io io) { g_default_io.store(io, std::memory_order_relaxed); }

std::unique_ptr<Log> Log::create(const std::string& path, bool overwrite, std::string& error, Io io) {
    const int flags = O_RDWR | O_CREAT | O_CLOEXEC | (overwrite ? O_TRUNC : O_EXCL);
    const int fd = ::open(path.c_str(), flags, 0644);
    if (fd < 0) {
        error = "cannot create " + path + ": " + std::strerror(errno);
        return nullptr;
    }
    std::unique_ptr<Log> log(new Log());
    log->fd_ = fd;
    log->path_ = path;
    log->io_ = Io::kWrite;
    if ((io == Io::kMapped || io == Io::kKeeper) && path.size() < kPathMax) {
        Keeper& k = keeper();
        std::lock_guard<std::mutex> lock(k.mu);
        if (start_keeper()) {
            for (int i = 0; i < kSlots; ++i) {
                if (k.slots[i].state.load(std::memory_order_relaxed) != 0) continue;
                // The keeper opens the file by name; an absolute path keeps
                // that right whatever the working directory.
                char* abs = ::realpath(path.c_str(), nullptr);
                if (abs == nullptr) break;
                if (std::strlen(abs) < kPathMax) {
                    std::strcpy(k.slots[i].path, abs);
                    k.slots[i].committed.store(0, std::memory_order_relaxed);
                    k.slots[i].state.store(1, std::memory_order_release);
                    log->slot_ = i;
                    log->io_ = Io::kMapped;
                    if (io == Io::kKeeper) {
                        for (int j = 0; j < kRings; ++j) {
                            Ring& r = k.rings[j];
                            if (r.state.load(std::memory_order_acquire) != 0) continue;
                            r.head.store(0, std::memory_order_relaxed);
                            r.tail.store(0, std::memory_order_relaxed);
                            r.error.store(0, std::memory_order_relaxed);
                            r.slot.store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
                            r.state.store(1, std::memory_order_release);
#ifdef MADV_POPULATE_WRITE
                            // The ring's pages made present now, before the
                            // run's loop: a first store to each is otherwise
                            // a page fault there (costly on this machine kind,
                            // see kPopulate). Best effort.
                            if (!k.populated[j]) {
                                const int saved = errno;
                                k.populated[j] = ::madvise(r.data, kRingBytes, MADV_POPULATE_WRITE) == 0;
                                errno = saved;
                            }
#endif
                            log->ring_ = j;
                            log->io_ = Io::kKeeper;
                            wake_keeper();  // it looks at most a millisecond apart while a ring is open
                            break;
                        }
                    }
                }
                std::free(abs);
                break;
            }
        }
    }
    return log;
}

Log::~Log() { close(); }

bool Log::fail(const std::string& what) {
    if (error_.empty()) error_ = what + " " + path_ + ": " + std::strerror(errno);
    return false;
}

bool Log::grow(std::uint64_t need) {
    std::uint64_t want = mapped_ == 0 ? kChunk : mapped_;
    while (want < need) want *= 2;
    if (want == mapped_) return true;
    // fallocate, not ftruncate: blocks reserved now, so a full disk is an
    // error here rather than a SIGBUS at some later store.
    if (::posix_fallocate(fd_, 0, static_cast<off_t>(want)) != 0) return fail("cannot grow");
    void* m = map_ == nullptr ? ::mmap(nullptr, want, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0)
                              : ::mremap(map_, mapped_, want, MREMAP_MAYMOVE);
    if (m == MAP_FAILED) return fail("cannot map");
    map_ = static_cast<char*>(m);
    mapped_ = want;
    return true;
}

void Log::populate(std::uint64_t need) {
    // Best effort: where the kernel lacks MADV_POPULATE_WRITE the stores
    // fault the pages in one by one, as before.
    // Up to a page boundary, and never past the mapping.
    const auto page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
    std::uint64_t end = (need + kPopulate + page - 1) / page * page;
    end = end > mapped_ ? mapped_ : end;
#ifdef MADV_POPULATE_WRITE
    if (populate_ok_ && end > populated_) {
        const int saved = errno;
        populate_ok_ = ::madvise(map_ + populated_, end - populated_, MADV_POPULATE_WRITE) == 0;
        errno = saved;
    }
#endif
    populated_ = end > populated_ ? end : populated_;
}

void Log::fall_back_to_write() {
    // A file system that cannot map or reserve (9p without a page cache, for
    // one): the log is written the old way. Nothing is lost: the first chunk
    // is only ever mapped before the first byte is stored.
    if (map_ != nullptr) ::munmap(map_, mapped_);
    map_ = nullptr;
    mapped_ = 0;
    (void)::ftruncate(fd_, 0);
    Keeper& k = keeper();
    std::lock_guard<std::mutex> lock(k.mu);
    if (k.slots != nullptr) k.slots[slot_].state.store(0, std::memory_order_release);
    slot_ = -1;
    io_ = Io::kWrite;
}

bool Log::ring_room(std::uint64_t need) {
    Ring& r = keeper().rings[ring_];
    const auto fits = [&] { return ring_pos_ + need - r.tail.load(std::memory_order_acquire) <= kRingBytes; };
    if (fits()) return true;
    // The keeper is a ring behind: let it have everything, uncommitted whole
    // records included (only a period of more than a ring's worth of frames
    // gets here with records uncommitted), and wait for it.
    r.head.store(ring_pos_, std::memory_order_release);
    if (!wait_for_keeper(r, fits)) {
        errno = ETIMEDOUT;
        return fail("the log keeper stopped writing");
    }
    return true;
}

bool Log::ring_put(std::uint32_t kind, Formatter format, const void* data, std::size_t n) {
    if (keeper().rings == nullptr) return true;  // a forked copy of the writer: the file is its parent's
    // Room for the record and for skipping to the ring's start.
    if (!ring_room(2 * (kHeaderBytes + round8(n)))) return false;
    ring_store(kind, format, data, n);
    return true;
}

unsigned char* Log::ring_claim(std::uint32_t kind, Formatter format, std::size_t n) {
    unsigned char* ring = keeper().rings[ring_].data;
    std::uint64_t off = ring_pos_ % kRingBytes;
    if (kRingBytes - off < kHeaderBytes + round8(n)) {
        if (kRingBytes - off >= kHeaderBytes) {
            const RecordHeader wrap{0, kRecordWrap, nullptr};
            std::memcpy(ring + off, &wrap, sizeof wrap);
        }
        ring_pos_ += kRingBytes - off;
        off = 0;
    }
    const RecordHeader h{static_cast<std::uint32_t>(n), kind, format};
    std::memcpy(ring + off, &h, sizeof h);
    ring_pos_ += kHeaderBytes + round8(n);
    return ring + off + kHeaderBytes;
}

void Log::ring_store(std::uint32_t kind, Formatter format, const void* data, std::size_t n) {
    std::memcpy(ring_claim(kind, format, n), data, n);
}

bool Log::append_record(Formatter format, const void* record, std::size_t n) {
    if (fd_ < 0 || !error_.empty()) return false;
    if (n > kMaxRecord || format == nullptr) {
        errno = EINVAL;
        return fail("a record too long for");
    }
    if (io_ != Io::kKeeper) {
        char buf[kMaxFormatted];
        return append(buf, format(record, buf, sizeof buf));
    }
    if (!ring_put(kRecordFormatted, format, record, n)) return false;
    size_ += n;
    return true;
}

void Log::set_keeper_pace(Pace p) {
    g_nap_after_records_ns.store(p == Pace::kFrugal ? kNapMax_ns : kNapPrompt_ns, std::memory_order_relaxed);
}

void* Log::record_space(Formatter format, std::size_t n) {
    if (io_ != Io::kKeeper || fd_ < 0 || !error_.empty() || n > kMaxRecord || format == nullptr ||
        keeper().rings == nullptr) {
        return nullptr;
    }
    if (!ring_room(2 * (kHeaderBytes + round8(n)))) return nullptr;  // failed: error() says why
    size_ += n;
    return ring_claim(kRecordFormatted, format, n);
}

bool Log::append(const char* data, std::size_t n) {
    if (fd_ < 0 || !error_.empty()) return false;
    if (io_ == Io::kKeeper) {
        for (std::size_t off = 0; off < n;) {
            const std::size_t m = n - off < kMaxFormatted ? n - off : kMaxFormatted;
            if (!ring_put(kRecordBytes, nullptr, data + off, m)) return false;
            off += m;
        }
        size_ += n;
        return true;
    }
    if (io_ == Io::kMapped && size_ == 0 && map_ == nullptr) {
        const int saved = errno;
        if (!grow(n)) {
            error_.clear();
            fall_back_to_write();
        }
        errno = saved;
    }
    if (io_ == Io::kWrite) {
        pending_.append(data, n);
        size_ += n;
        return true;
    }
    if (size_ + n > mapped_ && !grow(size_ + n)) return false;
    if (size_ + n > populated_) populate(size_ + n);
    std::memcpy(map_ + size_, data, n);
    size_ += n;
    if (size_ - released_ >= kRelease) {
        const auto page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
        const std::uint64_t upto = size_ / page * page;  // whole pages only: the last one is still being filled
        if (::madvise(map_ + released_, upto - released_, MADV_DONTNEED) == 0) released_ = upto;
    }
    return true;
}

bool Log::commit() {
    if (fd_ < 0 || !error_.empty()) return false;
    if (io_ == Io::kKeeper) {
        Ring* rings = keeper().rings;
        if (rings == nullptr) return true;  // a forked copy of the writer
        Ring& r = rings[ring_];
        if (const int e = r.error.load(std::memory_order_acquire); e != 0) {
            errno = e;
            return fail("cannot write");
        }
        r.head.store(ring_pos_, std::memory_order_release);
        return true;
    }
    if (io_ == Io::kMapped) {
        Slot* slots = keeper().slots;
        if (slots == nullptr) return true;  // a forked copy of the writer: the file is its parent's
        slots[slot_].committed.store(size_, std::memory_order_release);
        return true;
    }
    std::size_t off = 0;
    while (off < pending_.size()) {
        const ssize_t w = ::write(fd_, pending_.data() + off, pending_.size() - off);
        if (w < 0) {
            if (errno == EINTR) continue;
            return fail("cannot write");
        }
        off += static_cast<std::size_t>(w);
    }
    written_ += pending_.size();
    pending_.clear();
    return true;
}

bool Log::sync() {
    if (!commit()) return false;
    if (io_ != Io::kKeeper || keeper().rings == nullptr) return true;
    const Ring& r = keeper().rings[ring_];
    if (!wait_for_keeper(r, [&] { return r.tail.load(std::memory_order_acquire) == ring_pos_; })) {
        errno = ETIMEDOUT;
        return fail("the log keeper stopped writing");
    }
    return commit();  // reports an error the keeper met on the way
}

bool Log::close() {
    if (fd_ < 0) return error_.empty();
    bool ok = commit();
    if (io_ == Io::kKeeper) {
        Keeper& k = keeper();
        if (k.rings != nullptr) {
            Ring& r = k.rings[ring_];
            r.head.store(ring_pos_, std::memory_order_release);
            r.state.store(2, std::memory_order_release);
            if (!wait_for_keeper(r, [&] { return r.state.load(std::memory_order_acquire) == 3; })) {
                errno = ETIMEDOUT;
                ok = fail("the log keeper stopped writing");
            } else if (const int e = r.error.load(std::memory_order_acquire); e != 0) {
                errno = e;
                ok = fail("cannot write");
            }
            std::lock_guard<std::mutex> lock(k.mu);
            if (k.slots != nullptr) k.slots[slot_].state.store(0, std::memory_order_release);
            // Free for the next log once drained (a keeper that stopped
            // leaves it taken: one ring fewer, never a ring written twice).
            std::uint32_t drained = 3;
            r.state.compare_exchange_strong(drained, 0, std::memory_order_acq_rel);
        }
        slot_ = -1;
        ring_ = -1;
    }
    if (io_ == Io::kMapped) {
        if (map_ != nullptr) ::munmap(map_, mapped_);
        map_ = nullptr;
        if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) ok = fail("cannot truncate");
        Keeper& k = keeper();
        std::lock_guard<std::mutex> lock(k.mu);
        if (k.slots != nullptr) k.slots[slot_].state.store(0, std::memory_order_release);
        slot_ = -1;
    }
    if (::close(fd_) != 0) ok = fail("cannot close");
    fd_ = -1;
    return ok;
}

}  // namespace hilbench::mapped_log
