#pragma once
// Linux SocketCAN raw-socket transport.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "hilbench/can_protocol/transport.hpp"

namespace hilbench::can {

struct IdFilter {
    std::uint32_t id = 0;
    std::uint32_t mask = kStdIdMask;  // bits that must match
    bool extended = false;            // matches 29-bit frames (DroneCAN) instead of 11-bit ones
};

struct SocketCanOptions {
    std::string interface_name = "vcan0";
    // Kernel receive filters. Empty means "receive nothing but error frames":
    // callers must say which IDs they want.
    std::vector<IdFilter> filters;
    bool receive_error_frames = true;
    bool enable_fd = false;        // request CAN FD; needs an FD-capable MTU
    bool receive_own_frames = false;  // CAN_RAW_RECV_OWN_MSGS
    // A real driver's TX queue is short (qlen 10 on most adapters): when it
    // is full the kernel refuses a frame with ENOBUFS. send() then waits in
    // steps of tx_full_backoff and retries, for at most tx_full_timeout, so
    // that no frame is lost to a momentarily full queue; each wait is counted.
    std::chrono::microseconds tx_full_backoff{50};
    std::chrono::microseconds tx_full_timeout{200000};
};

// What send() had to wait for (SocketCan::tx_stats()).
struct TxStats {
    std::uint64_t frames_sent = 0;
    std::uint64_t frames_delayed = 0;  // frames that met a full TX queue at least once
    std::uint64_t full_waits = 0;      // ENOBUFS/EAGAIN answers waited out
    std::uint64_t frames_refused = 0;  // still refused after tx_full_timeout (kTxBufferFull)
    std::int64_t max_wait_us = 0;      // the longest a frame waited for the queue
};

class SocketCan final : public Transport {
public:
    // Opens, configures and binds the socket. On failure, `status` says why
    // and `error` names the failing call.
    static std::unique_ptr<SocketCan> open(const SocketCanOptions& options, TransportStatus& status,
                                           std::string& error);
    ~SocketCan() override;

    TransportStatus send(const Frame& frame) override;
    TransportStatus receive(Frame& frame, RxMeta& meta, std::chrono::microseconds timeout) override;
    [[nodiscard]] const std::string& last_error() const override { return last_error_; }
    [[nodiscard]] const std::string& name() const override { return name_; }
    [[nodiscard]] bool fd_enabled() const { return fd_enabled_; }
    [[nodiscard]] int native_handle() const { return fd_; }
    [[nodiscard]] const TxStats& tx_stats() const { return tx_; }

private:
    SocketCan(int fd, std::string name, bool fd_enabled);
    TransportStatus fail(const char* call, int err);

    int fd_ = -1;
    std::string name_;
    TxStats tx_;
    std::chrono::microseconds tx_full_backoff_{50};
    std::chrono::microseconds tx_full_timeout_{200000};
    bool fd_enabled_ = false;
    std::string last_error_;
};

// True when `name` is an existing kernel CAN network device (ARPHRD_CAN).
bool is_can_interface(const std::string& name);

}  // namespace hilbench::can
