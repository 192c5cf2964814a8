#include "hilbench/common/mapped_log.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace hilbench::mapped_log {

namespace {

constexpr std::uint64_t kChunk = 4u << 20;  // the file grows ahead by 4 MiB: one fallocate + mremap per 4 MiB
// Pages written are handed back every 1 MiB (MADV_DONTNEED: on a shared file
// mapping the dirty pages stay in the page cache and are written back), so
// the process's RSS does not grow with the length of the run (issue #16).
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

struct Keeper {
    Slot* slots = nullptr;
    bool running = false;
    int write_fd = -1;  // the bench's end of the keeper's pipe
    std::mutex mu;  // slot allocation (sweep workers open logs from several threads)
};

Keeper& keeper() {
    static Keeper k;
    return k;
}

// Runs in the forked child: only async-signal-safe calls from here on.
[[noreturn]] void keeper_main(int read_fd, Slot* slots) {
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
    char b;
    for (;;) {
        const ssize_t n = ::read(read_fd, &b, 1);
        if (n == 0) break;                 // the bench is gone
        if (n < 0 && errno != EINTR) break;
    }
    for (int i = 0; i < kSlots; ++i) {
        if (slots[i].state.load(std::memory_order_acquire) != 1) continue;
        const int fd = ::open(slots[i].path, O_WRONLY | O_CLOEXEC);
        if (fd < 0) continue;
        // Cut the zero padding of the chunk ahead: the file ends on the last
        // committed line.
        (void)::ftruncate(fd, static_cast<off_t>(slots[i].committed.load(std::memory_order_acquire)));
        ::close(fd);
    }
    ::_exit(0);
}

bool start_keeper() {
    Keeper& k = keeper();
    if (k.running) return true;
    void* mem = ::mmap(nullptr, sizeof(Slot) * kSlots, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) return false;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        ::munmap(mem, sizeof(Slot) * kSlots);
        return false;
    }
    auto* slots = static_cast<Slot*>(mem);  // zero-filled: every slot free
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        ::munmap(mem, sizeof(Slot) * kSlots);
        return false;
    }
    if (pid == 0) keeper_main(fds[0], slots);
    // The bench keeps the write end (close-on-exec, so a spawned node does
    // not hold it) and never writes to it: its end closes when it dies.
    ::close(fds[0]);
    k.slots = slots;
    k.running = true;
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
            kc.running = false;
        });
    }
    return true;
}

}  // namespace

Io Log::default_io() {
    const char* v = std::getenv("HILBENCH_LOG_IO");
    if (v != nullptr && std::strcmp(v, "flush") == 0) return Io::kWrite;
    return Io::kMapped;
}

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
    if (io == Io::kMapped && path.size() < kPathMax) {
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

bool Log::append(const char* data, std::size_t n) {
    if (fd_ < 0 || !error_.empty()) return false;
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

bool Log::close() {
    if (fd_ < 0) return error_.empty();
    bool ok = commit();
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
