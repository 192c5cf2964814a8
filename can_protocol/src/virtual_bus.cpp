#include "hilbench/can_protocol/virtual_bus.hpp"

#include <algorithm>

#include "hilbench/common/clock.hpp"

namespace hilbench::can {
namespace {
// Stamped like a SocketCAN receive (SO_TIMESTAMPNS, CLOCK_REALTIME).
std::int64_t realtime_ns() { return clock::realtime_ns(); }
}  // namespace

std::shared_ptr<VirtualBus> VirtualBus::create(std::string name, std::size_t queue_capacity) {
    return std::shared_ptr<VirtualBus>(new VirtualBus(std::move(name), queue_capacity));
}

std::unique_ptr<VirtualPort> VirtualBus::attach(std::vector<IdFilter> filters, bool receive_own_frames) {
    auto p = std::unique_ptr<VirtualPort>(new VirtualPort(shared_from_this(), name_, std::move(filters), receive_own_frames));
    std::lock_guard<std::mutex> lock(mutex_);
    ports_.push_back(p.get());
    return p;
}

std::uint64_t VirtualBus::frames_carried() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return carried_;
}

void VirtualBus::set_down(bool is_down) {
    std::lock_guard<std::mutex> lock(mutex_);
    down_ = is_down;
}

void VirtualBus::deliver(const VirtualPort* from, const Frame& f) {
    const std::int64_t t = realtime_ns();
    ++carried_;
    for (VirtualPort* p : ports_) {
        if ((p == from && !p->receive_own_) || !p->accepts(f)) {
            continue;
        }
        if (p->queue_.size() >= capacity_) {
            ++p->overflows_;
            continue;
        }
        p->queue_.emplace_back(f, t);
        p->cv_.notify_one();
    }
}

void VirtualBus::detach(VirtualPort* p) {
    std::lock_guard<std::mutex> lock(mutex_);
    ports_.erase(std::remove(ports_.begin(), ports_.end(), p), ports_.end());
}

VirtualPort::VirtualPort(std::shared_ptr<VirtualBus> bus, std::string name, std::vector<IdFilter> filters, bool own)
    : bus_(std::move(bus)), name_(std::move(name)), filters_(std::move(filters)), receive_own_(own) {}

VirtualPort::~VirtualPort() { bus_->detach(this); }

bool VirtualPort::accepts(const Frame& f) const {
    for (const auto& flt : filters_) {
        // As the kernel's CAN_RAW_FILTER with the EFF bit in the mask: the
        // frame kind must match too.
        if (f.extended == flt.extended && (f.id & flt.mask) == (flt.id & flt.mask)) {
            return true;
        }
    }
    return false;
}

std::uint64_t VirtualPort::overflows() const {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    return overflows_;
}

TransportStatus VirtualPort::send(const Frame& f) {
    if (f.len > (f.fd ? kFdMaxLen : kClassicMaxLen) || f.id > (f.extended ? kExtIdMask : kStdIdMask)) {
        last_error_ = "frame does not fit: id/len invalid";
        return TransportStatus::kFrameTooLong;
    }
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    if (bus_->down_) {
        last_error_ = "write on " + name_ + ": Network is down";
        return TransportStatus::kNetworkDown;
    }
    bus_->deliver(this, f);
    return TransportStatus::kOk;
}

bool VirtualPort::frame_waiting() const {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    return !queue_.empty();
}

TransportStatus VirtualPort::receive(Frame& f, RxMeta& meta, std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(bus_->mutex_);
    // wait_for reads the clock even when the predicate already holds.
    if (queue_.empty() && !cv_.wait_for(lock, timeout, [this] { return !queue_.empty(); })) {
        return TransportStatus::kTimeout;
    }
    f = queue_.front().first;
    meta = RxMeta{};
    meta.timestamp_ns = queue_.front().second;
    queue_.pop_front();
    return TransportStatus::kOk;
}

}  // namespace hilbench::can
