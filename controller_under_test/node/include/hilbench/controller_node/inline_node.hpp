#pragma once
// The node bound to the bench in the bench's own thread: send() hands each
// bench frame to the node at once (through the same ID filter the node's
// socket has) and queues the node's answer; receive() returns the queued
// answers. No thread, lock or wakeup per frame: the in-process lockstep
// path. Every frame still goes through the codec and the E2E checks on both
// sides, and the bench's fault injector and bus.log sit above this transport
// as above any other, so a run's outputs are the same as with the node on
// its own thread (the threaded path, ControllerHost's --inproc threaded).
#include <array>
#include <cstdint>
#include <string>

#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/controller_node/node.hpp"

namespace hilbench::node {

class InlineNode final : public can::Transport {
public:
    explicit InlineNode(const GainsFile& gains, std::string name = "inline0");

    can::TransportStatus send(const can::Frame& frame) override;
    // Returns a queued answer at once. With none queued, nothing can arrive
    // before the bench's next send: it waits out `timeout` (so that the
    // bench's silence timeouts keep their meaning) and returns kTimeout.
    can::TransportStatus receive(can::Frame& frame, can::RxMeta& meta, std::chrono::microseconds timeout) override;
    [[nodiscard]] const std::string& last_error() const override { return error_; }
    [[nodiscard]] const std::string& name() const override { return name_; }
    [[nodiscard]] bool frame_waiting() const override { return sink_.size > 0; }

    [[nodiscard]] NodeStats stats() const { return node_.stats(); }
    void use_dronecan(const binding::DroneCanNodeConfig& d) { node_.use_dronecan(d); }
    [[nodiscard]] std::uint64_t overflows() const { return sink_.overflows; }

private:
    // The node's side of the bus: what it sends is queued for the bench.
    struct Sink final : can::Transport {
        static constexpr std::size_t kCapacity = 64;  // 12 periods of answers
        std::array<can::Frame, kCapacity> q{};
        std::array<std::int64_t, kCapacity> t{};
        std::size_t head = 0, size = 0;
        std::size_t unstamped = 0;  // the newest frames, queued by the call under way, not yet stamped
        std::uint64_t overflows = 0;  // frames dropped because the bench did not read (a full socket buffer)
        std::string err, nm = "inline-node";
        can::TransportStatus send(const can::Frame& f) override;
        can::TransportStatus receive(can::Frame&, can::RxMeta&, std::chrono::microseconds) override {
            return can::TransportStatus::kTimeout;
        }
        [[nodiscard]] const std::string& last_error() const override { return err; }
        [[nodiscard]] const std::string& name() const override { return nm; }
    };

    void stamp_new_frames();  // the receive time of what the last call queued
    ControllerNode node_;
    Sink sink_;
    std::string name_;
    std::string error_;
};

}  // namespace hilbench::node
