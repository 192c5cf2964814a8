#pragma once
// The run's telemetry (channels.hpp) off the control loop's thread: the loop
// stores each period's row, each frame bus.log gets and each injected
// fault's start and end into a ring it shares with one recorder thread; the
// recorder formats them as JSON messages and writes signals.mcap
// (common/mcap_writer.hpp) and hands them to the live server (live.hpp),
// whichever the run has. Formatting never runs on the loop's thread: a
// sample costs the loop one copy into the ring.
//
// Nothing is dropped: signals.mcap holds every period and every frame. A
// full ring (a recorder starved of CPU) makes the loop wait for a slot,
// which a lockstep run does not notice (its results depend only on the
// inputs) and a realtime run reports as lateness. The ring holds
// kRingSlots samples, about a second of a 1 kHz run with its frames.
//
// Log time is the simulated time in ns, publish time the wall clock when
// the loop stored the sample (for a CAN frame: its bus.log timestamp).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "hilbench/can_protocol/frame.hpp"
#include "hilbench/common/mcap_writer.hpp"
#include "report/channels.hpp"
#include "report/checks.hpp"
#include "report/live.hpp"
#include "run_record.hpp"

namespace hilbench::bench::telemetry {

// What a period adds to its row: the bench's own timing.
struct PeriodTelemetry {
    double answer_latency_us = 0;       // NaN when unanswered
    double lateness_us = 0;             // NaN in lockstep
    std::uint64_t deadline_misses = 0;  // so far, periods
    bool deadline_missed = false;       // this period counted a deadline miss
};

// A check's name and unit, for /checks (the values come as the run goes).
struct CheckLabel {
    std::string name, unit;
};

class Recorder {
public:
    // Opens mcap_path (empty: no file; an existing one refused unless
    // overwrite) and writes the schemas and channels; live (or nullptr)
    // gets every message too. nullptr and a message when it cannot.
    // checks: the scenario's checks in order, for /checks.
    static std::unique_ptr<Recorder> create(const std::string& mcap_path, live::Server* live, bool overwrite,
                                            const std::string& scenario, std::vector<CheckLabel> checks,
                                            std::string& error);
    ~Recorder();  // close() with the run marked incomplete, if not closed
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // The loop's side: one call per period, per frame, per fault edge.
    void period(const Row& r, const PeriodTelemetry& tm);
    // /sensors: the measurement the controller was sent at t_s (a sample of
    // its own, so that runs without it keep their ring slots small).
    void sensed(double t_s, const double euler_deg[3], const double rate_dps[3]);
    // The checks' running values (CheckSet::running), in the labels' order:
    // one ring slot each, one /checks message when the last has come.
    void checks(double t_s, const std::vector<CheckOutcome>& running);
    void frame(double t_s, std::int64_t wall_us, bool tx, const can::Frame& f, bool error_frame);
    void event(double t_s, const std::string& kind, bool start, const std::string& detail);

    // Drains the ring, writes the verdict message and the run's metadata
    // ("hilbench.run": scenario, verdict, exit_code, cause, complete) and
    // closes the file. complete=false for a run that did not finish.
    bool close(double t_s, const std::string& verdict, int exit_code, const std::string& cause,
               const std::vector<CheckOutcome>& checks, bool complete);

    [[nodiscard]] std::uint64_t messages() const;  // in signals.mcap
    [[nodiscard]] std::uint64_t bytes() const;     // signals.mcap's size
    [[nodiscard]] std::uint64_t ring_waits() const { return ring_waits_; }
    [[nodiscard]] const std::string& error() const { return error_; }

    static constexpr std::size_t kRingSlots = 4096;

private:
    enum class SampleKind : std::uint8_t { kPeriod, kFrame, kEvent, kCheck, kSensed };
    struct PeriodSample {
        Row row;
        PeriodTelemetry timing;
    };
    struct SensedSample {
        double t_s;
        double euler_deg[3], rate_dps[3];
    };
    struct CheckSample {
        double t_s, value, limit;
        std::uint32_t index;  // into checks_
        bool passed;
    };
    struct FrameSample {
        double t_s;
        can::Frame frame;
        bool tx, error_frame;
    };
    struct EventSample {
        double t_s;
        bool start;
        char text[96];  // kind, NUL, detail, NUL
    };
    // One slot of the ring: a frame costs the loop its ~90 bytes, not a row's.
    struct Sample {
        SampleKind kind = SampleKind::kPeriod;
        std::uint64_t wall_ns = 0;
        union {
            PeriodSample period;
            FrameSample frame;
            EventSample event;
            CheckSample check;
            SensedSample sensed;
        };
        Sample() : period() {}
    };
    static_assert(std::is_trivially_copyable_v<PeriodSample> && std::is_trivially_copyable_v<FrameSample> &&
                      std::is_trivially_copyable_v<CheckSample> && std::is_trivially_copyable_v<SensedSample>,
                  "ring slots are overwritten member by member");

    Recorder() = default;
    Sample& claim();          // the next free slot (waits while the ring is full)
    void publish();           // hands the claimed slot to the recorder
    void run();               // the recorder thread
    void write(const Sample& s);
    void write_period(const PeriodSample& p, std::uint64_t wall_ns);
    void write_check(const CheckSample& c, std::uint64_t wall_ns);
    void write(Channel c, double t_s, std::uint64_t wall_ns, const Value* values);
    void emit(Channel c, std::uint64_t log_ns, std::uint64_t wall_ns, const char* data, std::size_t n);
    void stop_thread();

    std::unique_ptr<mcap::Writer> mcap_;  // none without signals.mcap
    live::Server* live_ = nullptr;
    std::uint64_t ring_waits_ = 0;
    std::uint16_t channel_ids_[kChannels] = {};
    std::unique_ptr<Sample[]> ring_;
    // Each side owns a cache line: its counter and its last look at the
    // other's, re-read only when the ring looks full (loop) or empty
    // (recorder), so that a sample does not move a line between the cores.
    alignas(64) std::atomic<std::uint64_t> head_{0};  // samples published (loop)
    std::uint64_t tail_seen_ = 0;                     // loop: tail_ when last read
    alignas(64) std::atomic<std::uint64_t> tail_{0};  // samples written (recorder)
    std::uint64_t head_seen_ = 0;                     // recorder: head_ when last read
    alignas(64) std::atomic<bool> stop_{false};
    std::thread thread_;
    std::string scenario_;
    std::vector<CheckLabel> checks_;
    std::string checks_list_;  // the /checks message being assembled (recorder thread)
    double next_flush_s_ = 1.0;  // the recorder closes a chunk at every simulated second
    bool closed_ = false;
    std::string error_;
    char buf_[kMaxMessage];
};

}  // namespace hilbench::bench::telemetry
