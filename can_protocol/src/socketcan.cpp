#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/can_protocol/interface_info.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if_arp.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>

namespace hilbench::can {

const char* to_string(TransportStatus s) noexcept {
    switch (s) {
        case TransportStatus::kOk: return "ok";
        case TransportStatus::kTimeout: return "timeout";
        case TransportStatus::kNoSuchInterface: return "no such interface";
        case TransportStatus::kBadInterfaceName: return "bad interface name";
        case TransportStatus::kNotCan: return "not a CAN interface";
        case TransportStatus::kNetworkDown: return "network down";
        case TransportStatus::kTxBufferFull: return "transmit buffer full";
        case TransportStatus::kFrameTooLong: return "frame too long";
        case TransportStatus::kShortRead: return "short read";
        case TransportStatus::kErrorFrame: return "CAN error frame";
        case TransportStatus::kPermission: return "permission denied";
        case TransportStatus::kSystemError: return "system error";
    }
    return "unknown";
}

namespace {

TransportStatus status_from_errno(int err) {
    switch (err) {
        case ENETDOWN: return TransportStatus::kNetworkDown;
        case ENODEV:
        case ENXIO: return TransportStatus::kNoSuchInterface;
        case ENOBUFS:
        case EAGAIN: return TransportStatus::kTxBufferFull;
        case EPERM:
        case EACCES: return TransportStatus::kPermission;
        case EMSGSIZE:
        case EINVAL: return TransportStatus::kFrameTooLong;
        default: return TransportStatus::kSystemError;
    }
}

std::int64_t monotonic_ns() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1'000'000'000LL + t.tv_nsec;
}

std::string describe(const char* call, const std::string& iface, int err) {
    std::string s = call;
    s += " on ";
    s += iface;
    s += ": ";
    s += std::strerror(err);
    return s;
}

bool valid_ifname(const std::string& name) {
    if (name.empty() || name.size() >= IFNAMSIZ) {
        return false;
    }
    for (char c : name) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                        c == '-' || c == '.';
        if (!ok) {
            return false;
        }
    }
    return true;
}

ErrorFrameInfo decode_error_frame(const can_frame& f) {
    ErrorFrameInfo e;
    const canid_t cls = f.can_id & CAN_ERR_MASK;
    e.raw_class = cls;
    e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
    e.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
    e.controller_problem = (cls & CAN_ERR_CRTL) != 0;
    e.protocol_violation = (cls & CAN_ERR_PROT) != 0;
    e.transceiver = (cls & CAN_ERR_TRX) != 0;
    e.no_ack = (cls & CAN_ERR_ACK) != 0;
    e.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
    e.bus_error = (cls & CAN_ERR_BUSERROR) != 0;
    e.restarted = (cls & CAN_ERR_RESTARTED) != 0;
    if (e.controller_problem) {
        const std::uint8_t c = f.data[1];
        e.error_warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
        e.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    }
    e.tx_error_count = f.data[6];
    e.rx_error_count = f.data[7];
    return e;
}

}  // namespace

bool is_can_interface(const std::string& name) {
    if (!valid_ifname(name)) {
        return false;
    }
    std::ifstream in("/sys/class/net/" + name + "/type");
    int type = -1;
    in >> type;
    return in && type == ARPHRD_CAN;
}

SocketCan::SocketCan(int fd, std::string name, bool fd_enabled)
    : fd_(fd), name_(std::move(name)), fd_enabled_(fd_enabled) {}

SocketCan::~SocketCan() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

TransportStatus SocketCan::fail(const char* call, int err) {
    last_error_ = describe(call, name_, err);
    return status_from_errno(err);
}

namespace {

// Checks that iface names an existing CAN interface; its index, or 0 with
// status and error set.
unsigned check_interface(const std::string& iface, TransportStatus& status, std::string& error) {
    if (!valid_ifname(iface)) {
        status = TransportStatus::kBadInterfaceName;
        error = "bad CAN interface name '" + iface + "': expected 1-15 characters from [A-Za-z0-9_.-]";
        return 0;
    }
    const unsigned ifindex = if_nametoindex(iface.c_str());
    if (ifindex == 0) {
        status = TransportStatus::kNoSuchInterface;
        error = "CAN interface '" + iface + "' does not exist (create it with vcan_setup/vcan up, or run under " +
                "vcan_setup/with-vcan)";
        return 0;
    }
    if (!is_can_interface(iface)) {
        status = TransportStatus::kNotCan;
        error = "interface '" + iface + "' exists but is not a CAN device";
        return 0;
    }
    return ifindex;
}

// A failed call: status and a message that names it.
struct CallCheck {
    const std::string& iface;
    TransportStatus& status;
    std::string& error;
    bool operator()(int rc, const char* call) const {
        if (rc == 0) return true;
        const int err = errno;
        status = status_from_errno(err);
        error = describe(call, iface, err);
        return false;
    }
};

// Kernel filters (only the protocol's IDs reach this socket), error frames,
// own frames and receive timestamps; every setsockopt checked.
bool set_options(int fd, const SocketCanOptions& o, const CallCheck& check) {
    std::vector<can_filter> filters;
    filters.reserve(o.filters.size());
    for (const auto& f : o.filters) {
        // The EFF bit in the mask makes the frame kind part of the match.
        filters.push_back(can_filter{f.extended ? (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG : f.id,
                                     (f.mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    const void* fptr = filters.empty() ? nullptr : filters.data();
    const auto flen = static_cast<socklen_t>(filters.size() * sizeof(can_filter));
    if (!check(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, fptr, flen), "setsockopt(CAN_RAW_FILTER)")) return false;
    const can_err_mask_t err_mask = o.receive_error_frames ? CAN_ERR_MASK : 0;
    if (!check(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask), "setsockopt(CAN_RAW_ERR_FILTER)")) {
        return false;
    }
    const int own = o.receive_own_frames ? 1 : 0;
    if (!check(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own), "setsockopt(CAN_RAW_RECV_OWN_MSGS)")) {
        return false;
    }
    const int one = 1;
    if (!check(setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one), "setsockopt(SO_TIMESTAMPNS)")) return false;
    // Hardware timestamps where the adapter offers them; vcan does not, and
    // the option failing is not an error (software stamps remain).
    const int ts_flags = SOF_TIMESTAMPING_RX_HARDWARE | SOF_TIMESTAMPING_RAW_HARDWARE;
    (void)setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &ts_flags, sizeof ts_flags);
    return true;
}

// CAN FD frames on this socket: the interface must have the FD MTU.
bool enable_fd_frames(int fd, const std::string& iface, const CallCheck& check) {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, iface.c_str(), iface.size() + 1);
    if (ioctl(fd, SIOCGIFMTU, &ifr) < 0) {
        check(-1, "ioctl(SIOCGIFMTU)");
        return false;
    }
    if (ifr.ifr_mtu != CANFD_MTU) {
        check.status = TransportStatus::kFrameTooLong;
        check.error = "CAN FD requested but " + iface + " has MTU " + std::to_string(ifr.ifr_mtu) + " (needs " +
                      std::to_string(CANFD_MTU) + "; 'ip link set " + iface + " mtu 72')";
        return false;
    }
    const int one = 1;
    return check(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one), "setsockopt(CAN_RAW_FD_FRAMES)");
}

}  // namespace

std::unique_ptr<SocketCan> SocketCan::open(const SocketCanOptions& o, TransportStatus& status, std::string& error) {
    const std::string& iface = o.interface_name;
    const unsigned ifindex = check_interface(iface, status, error);
    if (ifindex == 0) return nullptr;
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        const int err = errno;
        status = err == EAFNOSUPPORT ? TransportStatus::kNotCan : status_from_errno(err);
        error = describe("socket(PF_CAN, SOCK_RAW, CAN_RAW)", iface, err);
        return nullptr;
    }
    auto sock = std::unique_ptr<SocketCan>(new SocketCan(fd, iface, false));
    sock->tx_full_backoff_ = o.tx_full_backoff;
    sock->tx_full_timeout_ = o.tx_full_timeout;
    const CallCheck check{iface, status, error};
    if (!set_options(fd, o, check)) return nullptr;
    if (o.enable_fd) {
        if (!enable_fd_frames(fd, iface, check)) return nullptr;
        sock->fd_enabled_ = true;
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(ifindex);
    if (!check(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), "bind")) return nullptr;
    status = TransportStatus::kOk;
    error.clear();
    return sock;
}

namespace {

// What the driver did while the bench's TX queue stayed full, for the send
// timeout's message: whether it completed frames at all (a stalled
// controller or a bus where nobody acknowledges completes none), and the
// controller's state and error counters.
std::string full_queue_diagnosis(const std::string& iface, std::optional<std::uint64_t> tx_packets_before,
                                 std::int64_t before_ns, std::int64_t now_ns) {
    std::string err;
    const auto info = query_interface(iface, err);
    if (!info) return "interface state unreadable: " + err;
    std::string d;
    if (tx_packets_before && info->tx_packets) {
        d = "the driver completed " + std::to_string(*info->tx_packets - *tx_packets_before) + " frames in the last " +
            std::to_string((now_ns - before_ns) / 1'000'000) + " ms";
    }
    if (info->state) {
        d += (d.empty() ? "" : "; ") + ("controller " + *info->state);
        if (info->tx_error_counter && info->rx_error_counter) {
            d += ", error counters tx " + std::to_string(*info->tx_error_counter) + " rx " +
                 std::to_string(*info->rx_error_counter);
        }
    }
    return d.empty() ? "interface " + std::string(info->up ? "up" : "down") : d;
}

}  // namespace

TransportStatus SocketCan::send(const Frame& f) {
    const bool fd_frame = f.fd || f.len > kClassicMaxLen;
    if (f.len > (fd_frame ? kFdMaxLen : kClassicMaxLen) || (fd_frame && !fd_enabled_) ||
        f.id > (f.extended ? kExtIdMask : kStdIdMask)) {
        last_error_ = "frame does not fit: id/len invalid or CAN FD not enabled on " + name_;
        return TransportStatus::kFrameTooLong;
    }
    canfd_frame out{};
    out.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    out.len = f.len;
    // FD frames go with bit-rate switching: the data phase at the data rate
    // (what bus.log's "##1" says, and what the bus-load figures assume).
    if (fd_frame) out.flags = CANFD_BRS;
    std::memcpy(out.data, f.data.data(), f.len);
    const std::size_t size = fd_frame ? CANFD_MTU : CAN_MTU;
    std::int64_t waited_since_ns = -1;
    std::int64_t probed_ns = -1;  // when the driver's TX count was read during a long wait
    std::optional<std::uint64_t> tx_packets_probed;
    for (;;) {
        const ssize_t n = ::write(fd_, &out, size);
        if (n == static_cast<ssize_t>(size)) {
            ++tx_.frames_sent;
            if (waited_since_ns >= 0) {
                tx_.max_wait_us = std::max(tx_.max_wait_us, (monotonic_ns() - waited_since_ns) / 1000);
            }
            return TransportStatus::kOk;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
            // The driver's queue is full: wait for it to drain, never drop.
            const std::int64_t now = monotonic_ns();
            if (waited_since_ns < 0) {
                waited_since_ns = now;
                ++tx_.frames_delayed;
            }
            const std::int64_t timeout_ns = tx_full_timeout_.count() * 1000;
            if (now - waited_since_ns <= timeout_ns) {
                if (probed_ns < 0 && 8 * (now - waited_since_ns) >= timeout_ns) {
                    // An eighth of the timeout is already far longer than a
                    // queue takes to drain at 1 Mbit/s (10 frames, 1.3 ms):
                    // note the driver's progress once, so that a timeout can
                    // say what it did meanwhile (one netlink query).
                    std::string ignored;
                    if (const auto info = query_interface(name_, ignored)) tx_packets_probed = info->tx_packets;
                    probed_ns = monotonic_ns();
                }
                ++tx_.full_waits;
                const timespec pause{0, static_cast<long>(tx_full_backoff_.count() * 1000)};
                nanosleep(&pause, nullptr);
                continue;
            }
            const int full_errno = errno;
            ++tx_.frames_refused;
            const TransportStatus st = fail("write (TX queue still full after the send timeout)", full_errno);
            last_error_ += " (" + full_queue_diagnosis(name_, tx_packets_probed, probed_ns, now) + ")";
            return st;
        }
        if (n < 0) {
            return fail("write", errno);
        }
        last_error_ = "short write on " + name_;
        return TransportStatus::kShortRead;
    }
}

namespace {

// A received frame's time from its control messages: the kernel's software
// stamp, replaced by the raw hardware stamp when the driver gives one.
RxMeta receive_stamps(msghdr& msg) {
    RxMeta meta{};
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) {
            continue;
        }
        if (c->cmsg_type == SO_TIMESTAMPNS && meta.timestamp_ns == 0) {
            timespec t{};
            std::memcpy(&t, CMSG_DATA(c), sizeof t);
            meta.timestamp_ns = t.tv_sec * 1'000'000'000LL + t.tv_nsec;
        } else if (c->cmsg_type == SO_TIMESTAMPING) {
            timespec t[3]{};
            std::memcpy(t, CMSG_DATA(c), sizeof t);
            if (t[2].tv_sec != 0 || t[2].tv_nsec != 0) {  // [2] = raw hardware stamp
                meta.timestamp_ns = t[2].tv_sec * 1'000'000'000LL + t[2].tv_nsec;
                meta.hardware_timestamp = true;
            }
        }
    }
    return meta;
}

}  // namespace

TransportStatus SocketCan::receive(Frame& f, RxMeta& meta, std::chrono::microseconds timeout) {
    // Absolute deadline so that EINTR retries do not stretch the wait.
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t deadline_ns = now.tv_sec * 1'000'000'000LL + now.tv_nsec + timeout.count() * 1000LL;
    // Read first and wait only when nothing is queued: a period's answers
    // arrive together, so most frames cost one recvmsg and no ppoll
    // (docs/performance.md, syscalls per frame).
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec) * 3) + CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    ssize_t n = -1;
    for (;;) {
        msg = msghdr{};
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof control;
        n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
        if (n >= 0) {
            break;
        }
        if (errno == EINTR) {
            continue;
        }
        if (errno != EAGAIN && errno != EWOULDBLOCK) {
            return fail("recvmsg", errno);
        }
        clock_gettime(CLOCK_MONOTONIC, &now);
        const std::int64_t left_ns = deadline_ns - (now.tv_sec * 1'000'000'000LL + now.tv_nsec);
        if (left_ns <= 0) {
            return TransportStatus::kTimeout;
        }
        pollfd pfd{fd_, POLLIN, 0};
        const timespec ts{static_cast<time_t>(left_ns / 1'000'000'000LL), static_cast<long>(left_ns % 1'000'000'000LL)};
        const int pr = ppoll(&pfd, 1, &ts, nullptr);
        if (pr < 0) {
            if (errno == EINTR) {
                continue;
            }
            return fail("ppoll", errno);
        }
        if (pr == 0) {
            return TransportStatus::kTimeout;
        }
        if ((pfd.revents & POLLERR) != 0 && (pfd.revents & POLLIN) == 0) {
            int soerr = 0;
            socklen_t len = sizeof soerr;
            if (getsockopt(fd_, SOL_SOCKET, SO_ERROR, &soerr, &len) != 0) {
                soerr = errno;
            }
            return fail("ppoll(POLLERR)", soerr != 0 ? soerr : EIO);
        }
    }
    {
        if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
            last_error_ = "recvmsg on " + name_ + " returned " + std::to_string(n) + " bytes, not a whole frame";
            return TransportStatus::kShortRead;
        }
        meta = receive_stamps(msg);
        if ((in.can_id & CAN_ERR_FLAG) != 0) {
            can_frame ef{};
            std::memcpy(&ef, &in, sizeof ef);
            meta.error = decode_error_frame(ef);
            return TransportStatus::kErrorFrame;
        }
        f = Frame{};
        f.extended = (in.can_id & CAN_EFF_FLAG) != 0;
        f.id = in.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
        f.fd = n == static_cast<ssize_t>(CANFD_MTU);
        if (in.len > (f.fd ? kFdMaxLen : kClassicMaxLen)) {
            last_error_ = "recvmsg on " + name_ + " returned a frame with length " + std::to_string(in.len);
            return TransportStatus::kShortRead;
        }
        f.len = in.len;
        std::memcpy(f.data.data(), in.data, f.len);
        return TransportStatus::kOk;
    }
}

}  // namespace hilbench::can
