#include "hilbench/controller_node/inline_node.hpp"

#include <algorithm>
#include <thread>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/common/clock.hpp"

namespace hilbench::node {

InlineNode::InlineNode(const GainsFile& gains, std::string name) : node_(gains), name_(std::move(name)) {
    // A node announces its boot when it starts; the bench's readiness probe
    // drains it, as it drains a spawned node's.
    node_.announce_boot(sink_);
    stamp_new_frames();
}

void InlineNode::stamp_new_frames() {
    // What one call of the node queued becomes readable to the bench when
    // the call returns: one receive timestamp for all of it, taken now (one
    // clock read a step instead of one per frame; a read costs 30 ns in a
    // paravirtualised guest).
    if (sink_.unstamped == 0) return;
    const std::int64_t now = clock::realtime_ns();
    for (std::size_t k = sink_.size - sink_.unstamped; k < sink_.size; ++k) {
        sink_.t[(sink_.head + k) % Sink::kCapacity] = now;
    }
    sink_.unstamped = 0;
}

can::TransportStatus InlineNode::Sink::send(const can::Frame& f) {
    if (size == kCapacity) {
        // The oldest answer is lost, as a full socket receive buffer loses it.
        head = (head + 1) % kCapacity;
        --size;
        ++overflows;
    }
    const std::size_t at = (head + size) % kCapacity;
    q[at] = f;
    t[at] = 0;  // stamped by InlineNode::send when the node's step returns
    ++size;
    unstamped = std::min(unstamped + 1, size);
    return can::TransportStatus::kOk;
}

can::TransportStatus InlineNode::send(const can::Frame& f) {
    // The node's socket filter: the bench's ID group only, and (protocol
    // dronecan) the 29-bit frames, which the DroneCAN binding sorts itself.
    if (f.extended ? !node_.dronecan() : (f.id & can::kIdGroupMask) != can::kBenchIdBase) {
        return can::TransportStatus::kOk;
    }
    const bool ok = node_.step_lockstep(f, clock::monotonic_ns(), sink_);
    stamp_new_frames();
    if (!ok) {
        error_ = std::string("in-process node: ") + node_.last_error();
        return can::TransportStatus::kSystemError;
    }
    return can::TransportStatus::kOk;
}

can::TransportStatus InlineNode::receive(can::Frame& f, can::RxMeta& meta, std::chrono::microseconds timeout) {
    if (sink_.size == 0) {
        if (timeout.count() > 0) std::this_thread::sleep_for(timeout);
        return can::TransportStatus::kTimeout;
    }
    f = sink_.q[sink_.head];
    meta = can::RxMeta{};
    meta.timestamp_ns = sink_.t[sink_.head];
    sink_.head = (sink_.head + 1) % Sink::kCapacity;
    --sink_.size;
    return can::TransportStatus::kOk;
}

}  // namespace hilbench::node
