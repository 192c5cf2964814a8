#include "hilbench/bench/smoke.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "hilbench/can_protocol/crc8.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "hilbench/can_protocol/socketcan.hpp"


namespace hilbench::bench {
namespace {

using hilbench::can::Frame;
using hilbench::can::RxMeta;
using hilbench::can::SocketCan;
using hilbench::can::SocketCanOptions;
using hilbench::can::TransportStatus;
using namespace std::chrono_literals;

constexpr std::uint8_t kReadyTag = 0x01;
constexpr std::uint8_t kDoneTag = 0x02;

std::int64_t now_ns() { return hilbench::clock::monotonic_ns(); }

std::unique_ptr<SocketCan> open_or_explain(const std::string& iface, std::uint32_t rx_id_lo, std::uint32_t rx_id_hi,
                                           std::string& error) {
    SocketCanOptions o;
    o.interface_name = iface;
    for (std::uint32_t id = rx_id_lo; id <= rx_id_hi; ++id) {
        o.filters.push_back({id, hilbench::can::kStdIdMask});
    }
    TransportStatus st{};
    auto s = SocketCan::open(o, st, error);
    return s;
}

// Waits for a child with a bound on the wait, killing it if it overstays.
int reap(pid_t pid, std::chrono::milliseconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    int status = 0;
    for (;;) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) {
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        if (r < 0 && errno != EINTR) {
            return -1;
        }
        if (std::chrono::steady_clock::now() > until) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            return -2;
        }
        std::this_thread::sleep_for(5ms);
    }
}

}  // namespace

void smoke_request_payload(std::uint16_t seq, std::uint8_t out[8]) {
    out[0] = static_cast<std::uint8_t>(seq & 0xFFu);
    out[1] = static_cast<std::uint8_t>(seq >> 8);
    for (int i = 2; i < 7; ++i) {
        out[i] = static_cast<std::uint8_t>((seq * 37u + static_cast<unsigned>(i) * 11u) & 0xFFu);
    }
    out[7] = hilbench::can::crc8_j1850(out, 7);
}

void smoke_reply_payload(const std::uint8_t request[8], std::uint8_t out[8]) {
    for (int i = 0; i < 7; ++i) {
        out[i] = static_cast<std::uint8_t>(~request[i]);
    }
    out[7] = hilbench::can::crc8_j1850(out, 7);
}

namespace {

// The peer announces that its socket is bound; until then a request could
// be sent before anyone listens. "" when it did.
std::string wait_peer_ready(SocketCan& sock) {
    Frame f;
    RxMeta meta;
    for (;;) {
        const auto st = sock.receive(f, meta, 10s);
        if (st == TransportStatus::kTimeout) return "peer did not report ready within 10 s";
        if (st != TransportStatus::kOk) return std::string("receive failed: ") + sock.last_error();
        if (f.id == kSmokeDoneId && f.len == 1 && f.data[0] == kReadyTag) return "";
    }
}

// One request and its reply; the round trip in us, or a negative value with
// `error` set.
double exchange_one(SocketCan& sock, std::uint32_t seq, SmokeResult& r, std::string& error) {
    Frame req;
    req.id = kSmokeRequestId;
    req.len = 8;
    smoke_request_payload(static_cast<std::uint16_t>(seq), req.data.data());
    const std::int64_t t0 = now_ns();
    if (sock.send(req) != TransportStatus::kOk) {
        error = "send failed: " + sock.last_error();
        return -1;
    }
    ++r.sent;
    std::uint8_t expect[8];
    smoke_reply_payload(req.data.data(), expect);
    Frame f;
    RxMeta meta;
    for (;;) {
        const auto st = sock.receive(f, meta, 1s);
        if (st == TransportStatus::kTimeout) {
            error = "no reply to request " + std::to_string(seq) + " within 1 s";
            return -1;
        }
        if (st != TransportStatus::kOk) {
            error = std::string("receive failed: ") + hilbench::can::to_string(st) + ": " + sock.last_error();
            return -1;
        }
        if (f.id == kSmokeReplyId) break;
        ++r.bad_id;  // the kernel filter should have made this impossible
    }
    const double rtt = static_cast<double>(now_ns() - t0) / 1e3;
    if (f.len != 8 || std::memcmp(f.data.data(), expect, 8) != 0) {
        ++r.bad_payload;
    } else {
        ++r.received;
    }
    return rtt;
}

// The peer's final count of requests it saw; false when it never came.
bool read_peer_count(SocketCan& sock, SmokeResult& r) {
    Frame f;
    RxMeta meta;
    for (;;) {
        if (sock.receive(f, meta, 5s) != TransportStatus::kOk) return false;
        if (f.id == kSmokeDoneId && f.len == 5 && f.data[0] == kDoneTag) {
            r.peer_count = static_cast<std::uint32_t>(f.data[1]) | (static_cast<std::uint32_t>(f.data[2]) << 8) |
                           (static_cast<std::uint32_t>(f.data[3]) << 16) | (static_cast<std::uint32_t>(f.data[4]) << 24);
            return true;
        }
        ++r.bad_id;
    }
}

void conclude(SmokeResult& r, std::vector<double>& rtt_us, std::uint32_t frames) {
    std::sort(rtt_us.begin(), rtt_us.end());
    if (!rtt_us.empty()) {
        r.rtt_us_min = rtt_us.front();
        r.rtt_us_median = rtt_us[rtt_us.size() / 2];
        r.rtt_us_max = rtt_us.back();
    }
    r.ok = r.peer_exit == 0 && r.sent == frames && r.received == frames && r.bad_id == 0 && r.bad_payload == 0 &&
           r.peer_count == frames;
    if (!r.ok) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "mismatch: sent %u, good replies %u, bad ids %u, bad payloads %u, peer saw %u, peer exit %d",
                      r.sent, r.received, r.bad_id, r.bad_payload, r.peer_count, r.peer_exit);
        r.error = buf;
    }
}

}  // namespace

SmokeResult run_smoke(const std::string& iface, std::uint32_t frames, const std::string& peer_executable) {
    SmokeResult r;
    if (frames == 0 || frames > 65535) {
        r.error = "frame count must be in [1, 65535]";
        return r;
    }
    std::string err;
    auto sock = open_or_explain(iface, kSmokeReplyId, kSmokeDoneId, err);
    if (!sock) {
        r.error = err;
        return r;
    }
    const auto child = hilbench::process::spawn({peer_executable, "smoke-peer", "--iface", iface, "--frames", std::to_string(frames)});
    if (child.pid <= 0) {
        r.error = "cannot start peer '" + peer_executable + "': " + std::strerror(child.error);
        return r;
    }
    const pid_t pid = child.pid;
    auto fail = [&](std::string msg) {
        r.error = std::move(msg);
        kill(pid, SIGTERM);
        r.peer_exit = reap(pid, 2000ms);
        return r;
    };
    if (err = wait_peer_ready(*sock); !err.empty()) return fail(err);
    std::vector<double> rtt_us;
    rtt_us.reserve(frames);
    for (std::uint32_t seq = 0; seq < frames; ++seq) {
        const double rtt = exchange_one(*sock, seq, r, err);
        if (rtt < 0) return fail(err);
        rtt_us.push_back(rtt);
    }
    if (!read_peer_count(*sock, r)) return fail("peer did not send its final count");
    r.peer_exit = reap(pid, 5000ms);
    conclude(r, rtt_us, frames);
    return r;
}

int smoke_peer(const std::string& iface, std::uint32_t frames, int idle_timeout_ms) {
    std::string err;
    auto sock = open_or_explain(iface, kSmokeRequestId, kSmokeRequestId, err);
    if (!sock) {
        std::fprintf(stderr, "smoke-peer: %s\n", err.c_str());
        return 3;
    }
    Frame f;
    f.id = kSmokeDoneId;
    f.len = 1;
    f.data[0] = kReadyTag;
    if (sock->send(f) != TransportStatus::kOk) {
        std::fprintf(stderr, "smoke-peer: %s\n", sock->last_error().c_str());
        return 3;
    }
    std::uint32_t count = 0;
    RxMeta meta;
    while (count < frames) {
        const auto st = sock->receive(f, meta, std::chrono::milliseconds(idle_timeout_ms));
        if (st == TransportStatus::kTimeout) {
            std::fprintf(stderr, "smoke-peer: no request for %d ms after %u of %u\n", idle_timeout_ms, count, frames);
            return 1;
        }
        if (st != TransportStatus::kOk) {
            std::fprintf(stderr, "smoke-peer: %s: %s\n", hilbench::can::to_string(st), sock->last_error().c_str());
            return 1;
        }
        if (f.id != kSmokeRequestId || f.len != 8 || hilbench::can::crc8_j1850(f.data.data(), 7) != f.data[7]) {
            std::fprintf(stderr, "smoke-peer: unexpected frame id 0x%X len %u\n", f.id, f.len);
            return 1;
        }
        Frame reply;
        reply.id = kSmokeReplyId;
        reply.len = 8;
        smoke_reply_payload(f.data.data(), reply.data.data());
        if (sock->send(reply) != TransportStatus::kOk) {
            std::fprintf(stderr, "smoke-peer: %s\n", sock->last_error().c_str());
            return 1;
        }
        ++count;
    }
    Frame done;
    done.id = kSmokeDoneId;
    done.len = 5;
    done.data[0] = kDoneTag;
    for (int i = 0; i < 4; ++i) {
        done.data[static_cast<std::size_t>(1 + i)] = static_cast<std::uint8_t>(count >> (8 * i));
    }
    return sock->send(done) == TransportStatus::kOk ? 0 : 1;
}

}  // namespace hilbench::bench
