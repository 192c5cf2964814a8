#include "hilbench/can_protocol/container.hpp"
#include "run/faults.hpp"

#include <algorithm>
#include <limits>
#include <thread>

#include "hilbench/common/clock.hpp"

namespace hilbench::bench {
namespace {

// A delayed frame is stamped as the kernel would stamp its receive.
std::int64_t realtime_ns() { return clock::realtime_ns(); }

}  // namespace

FaultInjector::FaultInjector(can::Transport& inner, const std::vector<CanFault>& faults) : inner_(inner) {
    for (const auto& f : faults) {
        faults_.push_back({f, plant::Rng(f.seed), f.burst_frames});
    }
}

bool FaultInjector::active(const CanFault& f, bool to_controller) const {
    if (t_s_ < f.start_s || t_s_ >= f.end_s) {
        return false;
    }
    return f.direction == CanFault::Direction::kBoth ||
           f.direction == (to_controller ? CanFault::Direction::kToController : CanFault::Direction::kToBench);
}

bool FaultInjector::any_active() const {
    for (const auto& a : faults_) {
        if (t_s_ >= a.f.start_s && t_s_ < a.f.end_s) return true;
    }
    return false;
}

double FaultInjector::first_fault_start_s() const {
    double t = std::numeric_limits<double>::infinity();
    for (const auto& a : faults_) t = std::min(t, a.f.start_s);
    return t;
}

int FaultInjector::flood_frames() const {
    int n = 0;
    for (const auto& a : faults_) {
        if (a.f.kind == CanFault::Kind::kForeignFlood && active(a.f, true)) n += a.f.frames_per_period;
    }
    return n;
}

FaultInjector::Verdict FaultInjector::mangle(can::Frame& f, bool to_controller) {
    Verdict v;
    for (auto& a : faults_) {
        if (!active(a.f, to_controller)) continue;
        // The generator advances for every frame the fault sees, whatever
        // the outcome, so a rerun draws the same numbers.
        const double u = a.rng.uniform();
        switch (a.f.kind) {
            case CanFault::Kind::kSilence:
                if (!to_controller) {
                    ++silenced;
                    v.pass = false;
                    return v;
                }
                break;
            case CanFault::Kind::kDrop:
                if (a.f.burst_frames > 0) {
                    if (a.burst_left > 0) {
                        --a.burst_left;
                        ++dropped;
                        v.pass = false;
                        return v;
                    }
                } else if (u < a.f.probability) {
                    ++dropped;
                    v.pass = false;
                    return v;
                }
                break;
            case CanFault::Kind::kCorrupt:
                if (u < a.f.probability && f.len > 0) {
                    for (int b = 0; b < a.f.bits; ++b) {
                        const auto bit = static_cast<unsigned>(a.rng.next_u64() % (8u * f.len));
                        f.data[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
                    }
                    ++corrupted;
                }
                break;
            case CanFault::Kind::kDuplicate:
                if (u < a.f.probability) {
                    v.duplicate = true;
                    ++duplicated;
                }
                break;
            case CanFault::Kind::kDelay:
                v.delay_s = std::max(v.delay_s, a.f.delay_s);
                break;
            case CanFault::Kind::kReorder:
                if (u < a.f.probability) v.hold = true;
                break;
            case CanFault::Kind::kForeignFlood: break;
        }
    }
    if (v.delay_s > 0) ++delayed;
    return v;
}

can::TransportStatus FaultInjector::release_due_tx() {
    // Called for every frame sent and every receive: no clock read when
    // nothing is held back (a clock read is dear in a paravirtualised guest).
    if (tx_delayed_.empty()) return can::TransportStatus::kOk;
    const auto now = Clock::now();
    while (!tx_delayed_.empty() && tx_delayed_.front().due <= now) {
        const can::TransportStatus st = wire_send(tx_delayed_.front().f);
        tx_delayed_.pop_front();
        if (st != can::TransportStatus::kOk) return st;
    }
    return can::TransportStatus::kOk;
}

can::TransportStatus FaultInjector::emit(const can::Frame& f, double delay_s) {
    if (delay_s > 0 || !tx_delayed_.empty()) {
        // Behind a delayed frame every frame waits its turn: a delay never reorders.
        const auto due = Clock::now() + std::chrono::nanoseconds(static_cast<long long>(delay_s * 1e9));
        tx_delayed_.push_back({f, {}, std::max(due, tx_delayed_.empty() ? due : tx_delayed_.back().due)});
        return release_due_tx();
    }
    return wire_send(f);
}

can::TransportStatus FaultInjector::wire_send(const can::Frame& f) {
    if (tap_) wire_tx_.push_back(f);
    return inner_.send(f);
}

std::vector<can::Frame> FaultInjector::take_wire_tx() {
    std::vector<can::Frame> out;
    out.swap(wire_tx_);
    return out;
}

std::vector<can::Frame> FaultInjector::take_rx_touched() {
    std::vector<can::Frame> out;
    out.swap(rx_touched_);
    return out;
}

std::vector<FaultInjector::Loss> FaultInjector::take_rx_losses() {
    std::vector<Loss> out;
    out.swap(rx_losses_);
    return out;
}

bool FaultInjector::take_sync_lost() {
    const bool l = sync_lost_;
    sync_lost_ = false;
    return l;
}

void FaultInjector::note_loss(const can::Frame& original, bool to_controller, bool still_decodes) {
    if (original.extended) {
        // A DroneCAN frame that never arrives: the bench's DroneCAN side
        // judges what its loss costs (a frame lost from a multi-frame
        // transfer loses the transfer). Towards the controller the wire tap
        // shows what did arrive.
        if (!to_controller) rx_touched_.push_back(original);
        return;
    }
    if (still_decodes) return;  // a corruption the CRC missed: the frame still arrives as a (wrong) message
    // A CAN FD container lost (or refused by its CRC) loses every PDU in it.
    (void)can::for_each_pdu(original, [&](const can::Frame& pdu) {
        can::Message m;
        if (can::decode(pdu, m) != can::CodecStatus::kOk) return;  // not a protocol frame: nothing waits for it
        if (to_controller) {
            if (m.msg == can::Msg::kBenchSync) sync_lost_ = true;
        } else {
            rx_losses_.push_back({m.msg, m.counter});
        }
    });
}

bool FaultInjector::still_decodes(const can::Frame& f) {
    // A corrupted container arrives only if its own CRC and every PDU's pass.
    bool all = true;
    const can::CodecStatus st = can::for_each_pdu(f, [&](const can::Frame& pdu) {
        can::Message m;
        all = all && can::decode(pdu, m) == can::CodecStatus::kOk;
    });
    return st == can::CodecStatus::kOk && all;
}

can::TransportStatus FaultInjector::send(const can::Frame& in) {
    if (pass_through()) return wire_send(in);
    if (const auto st = release_due_tx(); st != can::TransportStatus::kOk) return st;
    can::Frame f = in;
    const std::uint64_t corrupted_before = corrupted;
    const Verdict v = mangle(f, true);
    if (!v.pass) {
        note_loss(in, true, false);
        return can::TransportStatus::kOk;  // lost on the wire: the sender cannot tell
    }
    if (corrupted != corrupted_before) {
        can::Message m;
        if (!in.extended) note_loss(in, true, still_decodes(f));  // a DroneCAN frame is judged as it reaches the wire
    }
    if (v.hold && !tx_held_) {
        tx_held_ = f;  // the next frame overtakes it
        ++reordered;
        return can::TransportStatus::kOk;
    }
    can::TransportStatus st = emit(f, v.delay_s);
    if (st == can::TransportStatus::kOk && v.duplicate) st = emit(f, v.delay_s);
    if (st == can::TransportStatus::kOk && tx_held_) {
        const can::Frame held = *tx_held_;
        tx_held_.reset();
        st = emit(held, v.delay_s);
    }
    return st;
}

can::TransportStatus FaultInjector::flush() {
    if (tx_held_) {
        const can::Frame held = *tx_held_;
        tx_held_.reset();
        if (const auto st = emit(held, 0); st != can::TransportStatus::kOk) return st;
    }
    while (!tx_delayed_.empty()) {
        std::this_thread::sleep_until(tx_delayed_.front().due);
        if (const auto st = release_due_tx(); st != can::TransportStatus::kOk) return st;
    }
    return can::TransportStatus::kOk;
}

FaultInjector::Clock::time_point FaultInjector::LazyDeadline::from(Clock::time_point now) {
    if (!set) {
        at = now + timeout;
        set = true;
    }
    return at;
}

can::TransportStatus FaultInjector::read_bus(can::Frame& f, can::RxMeta& m, LazyDeadline& deadline, bool& fell_due) {
    fell_due = false;
    // A frame already waiting on the bus (the in-process node's answers,
    // nearly always) is taken without a clock read.
    if (nothing_delayed() && inner_.frame_waiting()) {
        return inner_.receive(f, m, std::chrono::microseconds(0));
    }
    const auto now = Clock::now();
    if (!rx_delayed_.empty() && rx_delayed_.front().due <= now) {
        f = rx_delayed_.front().f;
        m = rx_delayed_.front().m;
        m.timestamp_ns = realtime_ns();  // it reaches the bench now
        rx_delayed_.pop_front();
        fell_due = true;
        return can::TransportStatus::kOk;
    }
    // Wait for the bus, but no longer than the next held frame's due time.
    auto until = deadline.from(now);
    if (!rx_delayed_.empty()) until = std::min(until, rx_delayed_.front().due);
    if (!tx_delayed_.empty()) until = std::min(until, tx_delayed_.front().due);
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - now);
    return inner_.receive(f, m, left.count() > 0 ? left : std::chrono::microseconds(0));
}

can::TransportStatus FaultInjector::receive(can::Frame& f, can::RxMeta& m, std::chrono::microseconds timeout) {
    if (pass_through()) return inner_.receive(f, m, timeout);
    // The period's frames to the controller are all sent: a held one goes now.
    if (tx_held_) {
        const can::Frame held = *tx_held_;
        tx_held_.reset();
        if (const auto st = emit(held, 0); st != can::TransportStatus::kOk) return st;
    }
    LazyDeadline deadline{timeout};
    for (;;) {
        if (const auto st = release_due_tx(); st != can::TransportStatus::kOk) return st;
        if (!pending_.empty()) {
            f = pending_.front().first;
            m = pending_.front().second;
            pending_.pop_front();
            return can::TransportStatus::kOk;
        }
        bool fell_due = false;
        const can::TransportStatus st = read_bus(f, m, deadline, fell_due);
        if (fell_due) return st;  // a delayed frame, already through the faults
        if (st == can::TransportStatus::kTimeout) {
            const auto now = Clock::now();
            if (now < deadline.from(now)) continue;  // a held frame fell due
            if (rx_held_) {
                // Nothing came to overtake it: deliver it late but whole.
                f = rx_held_->first;
                m = rx_held_->second;
                rx_held_.reset();
                return can::TransportStatus::kOk;
            }
            return st;
        }
        if (st != can::TransportStatus::kOk) {
            return st;
        }
        const can::Frame original = f;
        const std::uint64_t corrupted_before = corrupted;
        const Verdict v = mangle(f, false);
        if (!v.pass) {
            note_loss(original, false, false);
            continue;  // dropped before the bench saw it; keep waiting within the deadline
        }
        if (corrupted != corrupted_before) {
            can::Message seen;
            if (original.extended) {
                rx_touched_.push_back(original);  // it arrives corrupted: its transfer is lost
            } else {
                note_loss(original, false, still_decodes(f));
            }
        }
        if (v.delay_s > 0 || !rx_delayed_.empty()) {
            rx_delayed_.push_back({f, m, Clock::now() + std::chrono::nanoseconds(static_cast<long long>(v.delay_s * 1e9))});
            if (v.duplicate) rx_delayed_.push_back(rx_delayed_.back());
            continue;
        }
        if (v.hold && !rx_held_) {
            // A DroneCAN frame that is not its transfer's last, once
            // overtaken, breaks the transfer's toggle sequence.
            if (f.extended && f.len > 0 && (f.data[f.len - 1] & 0x40U) == 0) rx_touched_.push_back(original);
            rx_held_.emplace(f, m);
            ++reordered;
            continue;
        }
        if (v.duplicate) pending_.emplace_back(f, m);
        if (rx_held_) {
            pending_.push_back(*rx_held_);
            rx_held_.reset();
        }
        return st;
    }
}

void PlantFaultSchedule::apply_due(double t, plant::Plant& plant, plant::SensorModel& sensors) {
    for (std::size_t i = 0; i < faults_.size(); ++i) {
        const auto& pf = faults_[i];
        if (applied_[i] || t < pf.at_s) continue;
        applied_[i] = true;
        switch (pf.kind) {
            case PlantFault::Kind::kRotorEfficiency: health_.efficiency[static_cast<std::size_t>(pf.rotor)] = pf.efficiency; break;
            case PlantFault::Kind::kRotorFailure: health_.failed[static_cast<std::size_t>(pf.rotor)] = true; break;
            case PlantFault::Kind::kPayload: plant.model().set_payload(plant::Payload{pf.mass_kg, pf.offset_m}); break;
            case PlantFault::Kind::kSensorBias: {
                auto sp = sensors.parameters();
                sp.angle_bias_rad = pf.angle_bias_rad;
                sp.rate_bias_radps = pf.rate_bias_radps;
                sensors.set_parameters(sp);
                break;
            }
            case PlantFault::Kind::kSensorNan:
            case PlantFault::Kind::kSensorFreeze: break;  // SensorFaults applies these to each measurement
        }
        plant.model().set_health(health_);
    }
}

void SensorFaults::apply(double t, plant::Measurement& meas) {
    for (const auto& pf : faults_) {
        const bool on = t >= pf.at_s && t < pf.at_s + pf.duration_s;
        if (pf.kind == PlantFault::Kind::kSensorFreeze) {
            if (!on) {
                frozen_valid_ = false;
            } else if (!frozen_valid_) {
                frozen_ = meas;  // the value at the fault's start is held
                frozen_valid_ = true;
            } else {
                meas = frozen_;
            }
        } else if (pf.kind == PlantFault::Kind::kSensorNan && on) {
            (pf.signal < 3 ? meas.euler_rad(pf.signal) : meas.omega_B_radps(pf.signal - 3)) =
                std::numeric_limits<double>::quiet_NaN();
        }
    }
}

double SensorFaults::first_start_s() const {
    double t = std::numeric_limits<double>::infinity();
    for (const auto& pf : faults_) {
        if (pf.kind == PlantFault::Kind::kSensorNan || pf.kind == PlantFault::Kind::kSensorFreeze) t = std::min(t, pf.at_s);
    }
    return t;
}

can::Frame FloodSource::next() {
    can::Frame ff;
    ff.id = 0x7E0 + static_cast<std::uint32_t>(seq_++ % 16);  // foreign IDs
    ff.len = 8;
    return ff;
}

}  // namespace hilbench::bench
