#pragma once
// An in-process CAN bus with the same Transport interface as SocketCAN, for
// unit tests and fast in-process scenario runs. Frames sent on one port are
// delivered, in order, to every other port whose filters accept them (and to
// the sender too when it asked for its own frames), with a receive timestamp.
// Thread-safe: a controller may run on its own thread.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hilbench/can_protocol/socketcan.hpp"

namespace hilbench::can {

class VirtualBus;

class VirtualPort final : public Transport {
public:
    ~VirtualPort() override;
    TransportStatus send(const Frame& frame) override;
    TransportStatus receive(Frame& frame, RxMeta& meta, std::chrono::microseconds timeout) override;
    [[nodiscard]] bool frame_waiting() const override;
    [[nodiscard]] const std::string& last_error() const override { return last_error_; }
    [[nodiscard]] const std::string& name() const override { return name_; }
    // Frames dropped because this port's queue was full (like a socket's
    // receive buffer overflowing).
    [[nodiscard]] std::uint64_t overflows() const;

private:
    friend class VirtualBus;
    VirtualPort(std::shared_ptr<VirtualBus> bus, std::string name, std::vector<IdFilter> filters, bool own);
    bool accepts(const Frame& f) const;

    std::shared_ptr<VirtualBus> bus_;
    std::string name_;
    std::vector<IdFilter> filters_;
    bool receive_own_;
    std::string last_error_;
    // Guarded by bus_->mutex_.
    std::deque<std::pair<Frame, std::int64_t>> queue_;
    std::uint64_t overflows_ = 0;
    std::condition_variable cv_;
};

class VirtualBus : public std::enable_shared_from_this<VirtualBus> {
public:
    static std::shared_ptr<VirtualBus> create(std::string name = "vbus0", std::size_t queue_capacity = 4096);
    // Filters as for SocketCAN: empty = receive nothing.
    std::unique_ptr<VirtualPort> attach(std::vector<IdFilter> filters, bool receive_own_frames = false);
    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] std::uint64_t frames_carried() const;
    // Takes the bus down (sends fail with kNetworkDown) or up again, like
    // `ip link set vcan0 down`.
    void set_down(bool is_down);

private:
    friend class VirtualPort;
    VirtualBus(std::string name, std::size_t cap) : name_(std::move(name)), capacity_(cap) {}
    void deliver(const VirtualPort* from, const Frame& f);
    void detach(VirtualPort* p);

    std::string name_;
    std::size_t capacity_;
    mutable std::mutex mutex_;
    std::vector<VirtualPort*> ports_;
    std::uint64_t carried_ = 0;
    bool down_ = false;
};

}  // namespace hilbench::can
