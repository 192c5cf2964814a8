#pragma once
// CAN fault injection between the bench and the bus, deterministic in
// lockstep: each fault has its own seeded generator, which advances once for
// every frame the fault sees, and the runner sets the scenario time before
// each period.
//
// Delay holds a frame for delay_s of wall-clock time before it reaches the
// wire (to the controller) or the bench (to the bench); a delayed frame to
// the bench is stamped at its delivery, so latency includes the delay.
// Reorder holds a frame until the next one in the same direction has passed
// it (or, to the controller, until the bench starts waiting for answers: the
// frame then goes last in its period).
#include <chrono>
#include <deque>
#include <optional>
#include <vector>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/random.hpp"
#include "hilbench/plant_model/sensors.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

class FaultInjector final : public can::Transport {
public:
    FaultInjector(can::Transport& inner, const std::vector<CanFault>& faults);
    // Also decides, once a period, whether any fault can touch a frame now.
    void set_time(double t_s) {
        t_s_ = t_s;
        none_active_ = !any_active();
    }
    can::TransportStatus send(const can::Frame& f) override;
    can::TransportStatus receive(can::Frame& f, can::RxMeta& m, std::chrono::microseconds timeout) override;
    [[nodiscard]] const std::string& last_error() const override { return inner_.last_error(); }
    [[nodiscard]] const std::string& name() const override { return inner_.name(); }
    // A frame to read at once: one queued here, or one on the bus while
    // nothing is held back (a fault may still drop or hold it).
    [[nodiscard]] bool frame_waiting() const override {
        return !pending_.empty() || (nothing_delayed() && !tx_held_ && inner_.frame_waiting());
    }
    // Frames of a foreign ID to flood the bus with this period.
    [[nodiscard]] int flood_frames() const;
    [[nodiscard]] bool any_active() const;
    [[nodiscard]] double first_fault_start_s() const;
    // Sends every frame still held back (delay, reorder); the runner calls
    // it before it closes the log, so that nothing in flight is lost.
    can::TransportStatus flush();

    std::uint64_t dropped = 0, duplicated = 0, corrupted = 0, silenced = 0, delayed = 0, reordered = 0;
    [[nodiscard]] InjectedCounts counts() const { return {dropped, duplicated, corrupted, silenced, delayed, reordered}; }

    // What the injector itself destroyed, so that a lockstep step never waits
    // for a frame the bench knows will not come. A protocol frame the
    // injector dropped, silenced or corrupted beyond recognition, by message
    // and alive counter, in order.
    struct Loss {
        can::Msg msg;
        std::uint8_t counter;
    };
    // Losses towards the bench since the last call.
    std::vector<Loss> take_rx_losses();
    // True when a BENCH_SYNC sent since the last call was lost on its way to
    // the controller (dropped, or corrupted so that it no longer decodes):
    // that step will not be answered.
    bool take_sync_lost();
    // DroneCAN (29-bit) frames: with the tap on, every frame as it went onto
    // the wire towards the controller (after the faults: what the
    // controller's receiver gets), since the last call; and the frames
    // towards the bench that a fault destroyed or corrupted, as they were
    // sent (a corrupted one still arrives, changed).
    void tap_wire(bool on) { tap_ = on; }
    // A frame towards the controller is held back (delay, reorder): it
    // reaches the wire later.
    [[nodiscard]] bool holding_tx() const { return !tx_delayed_.empty() || tx_held_.has_value(); }
    std::vector<can::Frame> take_wire_tx();
    std::vector<can::Frame> take_rx_touched();

private:
    using Clock = std::chrono::steady_clock;
    // No frame held back with a due time, either way.
    [[nodiscard]] bool nothing_delayed() const { return rx_delayed_.empty() && tx_delayed_.empty(); }
    // No fault active now and nothing held, delayed or queued here: a frame
    // either way passes untouched, so it goes straight through. This is the
    // general path's outcome, without its copies and bookkeeping (1 kHz:
    // about 1 400 instructions a period, docs/performance.md); a fault's
    // generator advances only for frames it sees while active, so the draws
    // are the same.
    [[nodiscard]] bool pass_through() const {
        return none_active_ && nothing_delayed() && !tx_held_ && !rx_held_ && pending_.empty();
    }
    // A receive's deadline, read from the clock only when first needed:
    // before the first wait that could block, or when a frame is held back.
    // Frames already waiting are taken before it is read, so it starts later
    // by the time they took (microseconds, no waiting).
    struct LazyDeadline {
        std::chrono::microseconds timeout;
        Clock::time_point at{};
        bool set = false;
        Clock::time_point from(Clock::time_point now);
    };
    // One read from the bus for receive(): a waiting frame at once, a
    // delayed frame that fell due (fell_due: already through the faults), or
    // a wait up to the deadline or the next held frame's due time.
    can::TransportStatus read_bus(can::Frame& f, can::RxMeta& m, LazyDeadline& deadline, bool& fell_due);
    struct Active {
        CanFault f;
        plant::Rng rng;
        int burst_left = 0;
    };
    struct Verdict {
        bool pass = true;       // false: the frame is lost
        bool duplicate = false;
        bool hold = false;      // reorder
        double delay_s = 0;
    };
    struct Timed {
        can::Frame f;
        can::RxMeta m;
        Clock::time_point due;
    };
    [[nodiscard]] bool active(const CanFault& f, bool to_controller) const;
    Verdict mangle(can::Frame& f, bool to_controller);
    can::TransportStatus emit(const can::Frame& f, double delay_s);
    can::TransportStatus release_due_tx();
    can::Transport& inner_;
    std::vector<Active> faults_;
    double t_s_ = 0;
    bool none_active_ = false;  // set_time's finding; false until it is first called
    std::deque<std::pair<can::Frame, can::RxMeta>> pending_;  // ready for the bench: duplicates, passed-over frames
    std::deque<Timed> tx_delayed_, rx_delayed_;
    std::optional<can::Frame> tx_held_;
    std::optional<std::pair<can::Frame, can::RxMeta>> rx_held_;
    std::vector<Loss> rx_losses_;
    bool sync_lost_ = false;
    bool tap_ = false;
    std::vector<can::Frame> wire_tx_, rx_touched_;
    can::TransportStatus wire_send(const can::Frame& f);
    // The frame (or every PDU of its container) decodes as it arrived.
    static bool still_decodes(const can::Frame& f);
    void note_loss(const can::Frame& original, bool to_controller, bool still_decodes);
};

// Plant faults (rotor efficiency and failure, payload, sensor bias), each
// applied once when its time comes; they change the plant or the sensor
// model from then on.
class PlantFaultSchedule {
public:
    explicit PlantFaultSchedule(const std::vector<PlantFault>& faults) : faults_(faults), applied_(faults.size(), false) {}
    void apply_due(double t_s, plant::Plant& plant, plant::SensorModel& sensors);

private:
    const std::vector<PlantFault>& faults_;
    std::vector<bool> applied_;
    plant::RotorHealth health_;
};

// Sensor faults (NaN, freeze) act on what the controller is sent, not on the
// plant: signals.csv keeps the true values.
class SensorFaults {
public:
    explicit SensorFaults(const std::vector<PlantFault>& faults) : faults_(faults) {}
    void apply(double t_s, plant::Measurement& m);
    // Earliest start of a sensor fault (infinity without one).
    [[nodiscard]] double first_start_s() const;

private:
    const std::vector<PlantFault>& faults_;
    plant::Measurement frozen_;
    bool frozen_valid_ = false;
};

// Foreign-ID frames for a foreign_flood fault (IDs 0x7E0-0x7EF, round robin).
class FloodSource {
public:
    [[nodiscard]] can::Frame next();

private:
    std::uint64_t seq_ = 0;
};

}  // namespace hilbench::bench
