#pragma once
// What one run measured: a row per control period and the counters the
// loop kept. The checks (checks.hpp) and the writers (summary.hpp,
// signals_csv.hpp, junit.hpp) read it; nothing in here does I/O.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hilbench/common/airframe.hpp"

#include "fields.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/common/quantiles.hpp"

namespace hilbench::bench {

// One control period as signals.csv records it. Degrees here: this is the
// report surface.
struct Row {
    double t_s = 0;
    double ref_deg[3] = {0, 0, 0};    // roll, pitch (deg), yaw rate (deg/s)
    double rate_ref_dps[2] = {0, 0};  // p*, q* (deg/s), control: rate only
    double euler_deg[3] = {0, 0, 0};
    double rate_dps[3] = {0, 0, 0};
    int rotors = 6;  // the airframe's: motor[] and rotor_radps[] hold this many
    double motor[airframe::kMaxRotors] = {};
    double rotor_radps[airframe::kMaxRotors] = {};
    double dist_Nm[3] = {0, 0, 0};
    double dhat_Nm[3] = {0, 0, 0};
    bool answered = false;
    std::uint8_t faults = 0;
    // The mixer's working band this period (ESC units): base throttle -+
    // u_max / thrust_per_esc, within the ESC range. Not in signals.csv.
    double band_lo = 0, band_hi = 1;
};

// A motor command at the mixer's band edge: within this of lo or hi.
inline constexpr double kBandEdgeTolerance = 1e-3;  // ESC units; the frames resolve 2e-5
inline bool at_band_edge(double cmd, const Row& r) {
    return std::abs(cmd - r.band_lo) <= kBandEdgeTolerance || std::abs(cmd - r.band_hi) <= kBandEdgeTolerance;
}

// Motor chatter over consecutive rows: the squared period-to-period command
// changes, and the samples at the mixer band's edges. One definition for the
// whole-run metrics (RowStats: motor_ripple_rms, motor_band_edge_fraction)
// and the windowed checks of the same names.
struct MotorChatter {
    double sq_change[airframe::kMaxRotors] = {};  // per motor, ESC units^2
    std::uint64_t changes = 0;                 // consecutive row pairs counted
    std::uint64_t rows = 0;
    std::uint64_t edge_samples = 0;  // motor samples at a band edge, of rotors * rows
    double prev[airframe::kMaxRotors] = {};
    int rotors = 6;
    bool have_prev = false;
    void add(const Row& r) {
        rotors = r.rotors;
        if (have_prev) {
            for (int i = 0; i < rotors; ++i) sq_change[i] += (r.motor[i] - prev[i]) * (r.motor[i] - prev[i]);
            ++changes;
        }
        for (int i = 0; i < rotors; ++i) {
            prev[i] = r.motor[i];
            if (at_band_edge(r.motor[i], r)) ++edge_samples;
        }
        ++rows;
        have_prev = true;
    }
    // The next row does not follow the last one added (a window's gap): no
    // change is counted across it.
    void interrupt() { have_prev = false; }
    // RMS change of motor i, and of all motors together.
    [[nodiscard]] double ripple_rms(int i) const {
        return changes > 0 ? std::sqrt(sq_change[i] / static_cast<double>(changes)) : 0.0;
    }
    [[nodiscard]] double ripple_rms() const {
        double all = 0;
        for (int i = 0; i < rotors; ++i) all += sq_change[i];
        return changes > 0 ? std::sqrt(all / (rotors * static_cast<double>(changes))) : 0.0;
    }
    [[nodiscard]] double edge_fraction() const {
        return rows > 0 ? static_cast<double>(edge_samples) / (rotors * static_cast<double>(rows)) : 0.0;
    }
};

// An attitude error wrapped into [-180, 180] deg before any metric: a vehicle
// that tumbled once is 360 deg from where it started, not 360 deg wrong.
inline double wrap_error_deg(double e) { return std::remainder(e, 360.0); }

// Frames the receive path rejected, by the codec's stable error code.
inline constexpr std::size_t kCodecStatusCount = 11;
struct CodecErrorCounts {
    std::array<std::uint64_t, kCodecStatusCount> by_code{};
    void count(can::CodecStatus s) { ++by_code[static_cast<std::size_t>(s)]; }
    [[nodiscard]] std::uint64_t of(can::CodecStatus s) const { return by_code[static_cast<std::size_t>(s)]; }
};

// What the fault injector did to the bus.
struct InjectedCounts {
    std::uint64_t dropped = 0, duplicated = 0, corrupted = 0, silenced = 0, delayed = 0, reordered = 0;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"dropped", "frames", "frames the fault injector dropped"}, s.dropped);
        v(Field{"duplicated", "frames", "frames it sent twice"}, s.duplicated);
        v(Field{"corrupted", "frames", "frames it sent with a flipped payload bit"}, s.corrupted);
        v(Field{"silenced", "frames", "frames it withheld while a link was silenced"}, s.silenced);
        v(Field{"delayed", "frames", "frames it held back by a delay"}, s.delayed);
        v(Field{"reordered", "frames", "frames it sent out of order"}, s.reordered);
    }
};

// `hilbench run --live`: what the Foxglove WebSocket server did
// (report/live.hpp). Drops and refusals are counted, never silent.
struct LiveSummary {
    std::string address;                     // as bound, ADDR:PORT
    std::uint64_t connections = 0;           // clients accepted over the run
    std::uint64_t max_clients_at_once = 0;
    std::uint64_t messages_published = 0;    // handed to the server by the recorder
    std::uint64_t messages_sent = 0;         // message frames sent, summed over clients
    std::uint64_t dropped_queue_full = 0;    // oldest messages dropped: the server thread fell behind
    std::uint64_t dropped_slow_client = 0;   // messages a client did not get: its socket held kMaxClientBacklog
    std::uint64_t refused_bad_json = 0;      // client text that is not a JSON object
    std::uint64_t refused_unknown_op = 0;    // a JSON op the protocol (as served) does not have
    std::uint64_t refused_bad_subscription = 0;  // subscribe to a channel that does not exist, or malformed
    std::uint64_t refused_binary = 0;        // client binary messages (no client publishing is offered)
    std::uint64_t refused_too_big = 0;       // a client frame over kMaxClientMessage: connection closed
    std::uint64_t refused_too_many_clients = 0;  // handshakes refused past kMaxClients
    std::uint64_t refused_handshake = 0;     // handshakes that did not complete: no foxglove.websocket.v1, not WebSocket, dropped

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"address", "", "the address the server listened on"}, s.address);
        v(Field{"connections", "connections", "clients accepted over the run"}, s.connections);
        v(Field{"max_clients_at_once", "connections", "most clients connected at one time"}, s.max_clients_at_once);
        v(Field{"messages_published", "messages", "messages handed to the server"}, s.messages_published);
        v(Field{"messages_sent", "messages", "message frames sent, summed over the clients"}, s.messages_sent);
        v(Field{"dropped_queue_full", "messages", "oldest messages dropped because the server's queue was full"},
          s.dropped_queue_full);
        v(Field{"dropped_slow_client", "messages", "messages skipped for a client whose socket held too much unsent"},
          s.dropped_slow_client);
        v(Field{"refused_bad_json", "messages", "client messages that were not a JSON object"}, s.refused_bad_json);
        v(Field{"refused_unknown_op", "messages", "client messages with an op the server does not offer"},
          s.refused_unknown_op);
        v(Field{"refused_bad_subscription", "messages", "subscriptions to channels that do not exist, or malformed"},
          s.refused_bad_subscription);
        v(Field{"refused_binary", "messages", "client binary messages (client publishing is not offered)"},
          s.refused_binary);
        v(Field{"refused_too_big", "connections", "connections closed for a message over the size limit"},
          s.refused_too_big);
        v(Field{"refused_too_many_clients", "connections", "handshakes refused past the client limit"},
          s.refused_too_many_clients);
        v(Field{"refused_handshake", "connections",
                "handshakes that did not complete (no foxglove.websocket.v1 subprotocol, not a WebSocket request, or "
                "the connection dropped mid-handshake)"},
          s.refused_handshake);
    }
};

// signals.mcap and the live stream (report/telemetry.hpp).
struct TelemetrySummary {
    std::uint64_t mcap_messages = 0;  // 0 without signals.mcap
    std::uint64_t mcap_bytes = 0;
    std::uint64_t ring_waits = 0;     // samples the loop stored only after waiting for the recorder
    std::optional<LiveSummary> live;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"mcap_messages", "messages", "messages in signals.mcap (0 without it)"}, s.mcap_messages);
        v(Field{"mcap_bytes", "bytes", "signals.mcap's size"}, s.mcap_bytes);
        v(Field{"ring_waits", "samples", "samples the loop could store only after waiting for the recorder thread"},
          s.ring_waits);
        v(Field{"live", "", "hilbench run --live: the Foxglove WebSocket server"}, s.live);
    }
};

// The plant's integrator and what it cost over the run (summary.json
// plant_solver): CVODE's counts are deterministic, so a golden comparison
// keeps them.
struct PlantSolverSummary {
    std::string integrator;   // CVODE Adams
    std::string integration;  // restart | continuous | continuous-rate
    std::string vector_ops;   // serial | fixed
    double rtol = 0, atol = 0;
    long periods = 0, steps = 0, rhs_evals = 0, error_test_failures = 0, restarts = 0;
    double steps_per_period = 0, rhs_evals_per_period = 0;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"integrator", "", "the ODE integrator"}, s.integrator);
        v(Field{"integration", "", "how the integrator crosses control periods: restart, continuous or continuous-rate"},
          s.integration);
        v(Field{"vector_ops", "", "the N_Vector operations: serial or fixed (fixed-length)"}, s.vector_ops);
        v(Field{"rtol", "1", "relative tolerance"}, s.rtol);
        v(Field{"atol", "state units", "absolute tolerance"}, s.atol);
        v(Field{"periods", "periods", "control periods integrated"}, s.periods);
        v(Field{"steps", "steps", "CVODE internal steps"}, s.steps);
        v(Field{"rhs_evals", "evaluations", "right-hand-side evaluations"}, s.rhs_evals);
        v(Field{"error_test_failures", "failures", "local error test failures"}, s.error_test_failures);
        v(Field{"restarts", "restarts", "CVodeReInit calls"}, s.restarts);
        v(Field{"steps_per_period", "steps", "internal steps per control period"}, s.steps_per_period);
        v(Field{"rhs_evals_per_period", "evaluations", "right-hand-side evaluations per control period"},
          s.rhs_evals_per_period);
    }
};

// The protocol on the bus and the load it made (summary.json protocol): the
// frames' time on the wire with worst-case stuffing, every frame sent and
// received (foreign ones included), over the simulated time.
// protocol: dronecan: what the vehicle's side of the bus saw.
struct DroneCanSummary {
    std::uint64_t controller_node = 0;
    std::uint64_t imu_transfers_sent = 0;
    std::uint64_t imu_transfers_lost = 0;        // known not to reach the controller whole (a fault took a frame)
    std::uint64_t commands = 0;                  // RawCommand transfers accepted
    double command_rate_hz = 0;                  // of them per second of simulated time
    std::uint64_t commands_lost = 0;             // RawCommand transfers a fault destroyed
    std::uint64_t command_timeouts = 0;          // times an ESC stopped its motor for want of RawCommand
    double timed_out_s = 0;                      // simulated time with at least one ESC timed out
    std::uint64_t negative_commands = 0;         // RawCommand values below 0, each a stop
    std::uint64_t frames_refused = 0;            // DroneCAN frames the bench's receivers refused (every code)
    std::uint64_t foreign_frames = 0;            // 29-bit frames of no type the vehicle follows
    std::uint64_t arming_status = 0;             // safety.ArmingStatus transfers from the controller
    std::uint64_t armed_last = 0;                // its last status (255 fully armed; 0 disarmed)
    std::uint64_t node_status = 0;               // NodeStatus transfers from the controller
    std::uint64_t node_health_worst = 0;         // the worst health it reported (0 OK .. 3 CRITICAL)
    std::uint64_t node_health_not_ok = 0;        // NodeStatus transfers with health other than OK
    std::uint64_t node_info_answered = 0;        // GetNodeInfo requests answered
    std::uint64_t published_transfers = 0;       // transfers the simulated nodes sent (every type)

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"controller_node", "node id", "the flight controller's node id"}, s.controller_node);
        v(Field{"imu_transfers_sent", "transfers", "ahrs.RawIMU transfers the IMU node sent"}, s.imu_transfers_sent);
        v(Field{"imu_transfers_lost", "transfers", "of them known not to reach the controller whole"}, s.imu_transfers_lost);
        v(Field{"commands", "transfers", "esc.RawCommand transfers the ESCs accepted"}, s.commands);
        v(Field{"command_rate_hz", "Hz", "RawCommand transfers per second of simulated time"}, s.command_rate_hz);
        v(Field{"commands_lost", "transfers", "RawCommand transfers a fault destroyed"}, s.commands_lost);
        v(Field{"command_timeouts", "events", "times an ESC stopped its motor for want of RawCommand"}, s.command_timeouts);
        v(Field{"timed_out_s", "s", "simulated time with at least one ESC timed out"}, s.timed_out_s);
        v(Field{"negative_commands", "values", "RawCommand values below 0, each a stop"}, s.negative_commands);
        v(Field{"frames_refused", "frames", "DroneCAN frames the vehicle's receivers refused"}, s.frames_refused);
        v(Field{"foreign_frames", "frames", "29-bit frames of a type or node the vehicle does not follow"}, s.foreign_frames);
        v(Field{"arming_status", "transfers", "safety.ArmingStatus transfers from the controller"}, s.arming_status);
        v(Field{"armed_last", "", "the last ArmingStatus (255 fully armed, 0 disarmed)"}, s.armed_last);
        v(Field{"node_status", "transfers", "NodeStatus transfers from the controller"}, s.node_status);
        v(Field{"node_health_worst", "", "the worst health the controller reported (0 OK .. 3 CRITICAL)"},
          s.node_health_worst);
        v(Field{"node_health_not_ok", "transfers", "NodeStatus transfers with a health other than OK"},
          s.node_health_not_ok);
        v(Field{"node_info_answered", "requests", "GetNodeInfo requests the simulated nodes answered"},
          s.node_info_answered);
        v(Field{"published_transfers", "transfers", "transfers the simulated nodes sent, every type"},
          s.published_transfers);
    }
};

struct ProtocolSummary {
    std::string kind;  // classic | fd | dronecan
    double bitrate_bps = 0;
    std::optional<double> data_bitrate_bps;  // fd only
    std::uint64_t frames = 0, fd_frames = 0;
    double frames_per_period = 0;
    double wire_s = 0;
    double bus_load_percent = 0;
    std::string stuffing;  // "worst case"
    std::optional<DroneCanSummary> dronecan;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"kind", "",
                "the bench protocol: classic (8-byte frames), fd (one container a period each way) or dronecan (the "
                "bench as a DroneCAN vehicle)"},
          s.kind);
        v(Field{"bitrate_bps", "bit/s", "nominal (arbitration) bit rate the load is computed at"}, s.bitrate_bps);
        v(Field{"data_bitrate_bps", "bit/s", "CAN FD data-phase bit rate"}, s.data_bitrate_bps);
        v(Field{"frames", "frames", "frames on the bus, sent and received"}, s.frames);
        v(Field{"fd_frames", "frames", "of them CAN FD frames"}, s.fd_frames);
        v(Field{"frames_per_period", "frames", "frames per control period"}, s.frames_per_period);
        v(Field{"wire_s", "s", "the frames' time on the wire"}, s.wire_s);
        v(Field{"bus_load_percent", "%", "time on the wire over the simulated time"}, s.bus_load_percent);
        v(Field{"stuffing", "", "the bit-stuffing assumption of wire_s"}, s.stuffing);
        v(Field{"dronecan", "", "protocol dronecan: the vehicle's side of the bus"}, s.dronecan);
    }
};

// The kernel's view of a CAN interface at one moment; only `error` when it
// could not be read. Controller-only figures are absent on a vcan.
struct LinkSnapshot {
    std::optional<std::string> error;
    std::optional<bool> up;
    std::optional<std::uint32_t> mtu, tx_queue_len;
    std::optional<std::string> state;
    std::optional<std::uint32_t> bitrate_bps, restart_ms;
    std::optional<std::uint16_t> tx_error_counter, rx_error_counter;
    std::optional<std::uint32_t> bus_errors, error_warning, error_passive, bus_off, arbitration_lost, restarts;
    std::optional<std::uint64_t> tx_packets, rx_packets, tx_errors, rx_errors, tx_dropped, rx_dropped, rx_over_errors;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"error", "", "why the interface could not be read"}, s.error);
        v(Field{"up", "", "the interface is up"}, s.up);
        v(Field{"mtu", "bytes", "16 classic, 72 CAN FD"}, s.mtu);
        v(Field{"tx_queue_len", "frames", "the netdev's TX queue length"}, s.tx_queue_len);
        v(Field{"state", "", "controller state: error-active, error-warning, error-passive, bus-off, stopped, sleeping"},
          s.state);
        v(Field{"bitrate_bps", "bit/s", "the controller's bit rate"}, s.bitrate_bps);
        v(Field{"restart_ms", "ms", "automatic bus-off restart delay"}, s.restart_ms);
        v(Field{"tx_error_counter", "1", "transmit error counter"}, s.tx_error_counter);
        v(Field{"rx_error_counter", "1", "receive error counter"}, s.rx_error_counter);
        v(Field{"bus_errors", "1", "bus errors since the interface was created"}, s.bus_errors);
        v(Field{"error_warning", "1", "entries into error-warning"}, s.error_warning);
        v(Field{"error_passive", "1", "entries into error-passive"}, s.error_passive);
        v(Field{"bus_off", "1", "entries into bus-off"}, s.bus_off);
        v(Field{"arbitration_lost", "1", "arbitrations lost"}, s.arbitration_lost);
        v(Field{"restarts", "1", "controller restarts"}, s.restarts);
        v(Field{"tx_packets", "frames", "frames the driver completed"}, s.tx_packets);
        v(Field{"rx_packets", "frames", "frames the driver received"}, s.rx_packets);
        v(Field{"tx_errors", "frames", "transmit errors"}, s.tx_errors);
        v(Field{"rx_errors", "frames", "receive errors"}, s.rx_errors);
        v(Field{"tx_dropped", "frames", "frames dropped on transmit"}, s.tx_dropped);
        v(Field{"rx_dropped", "frames", "frames dropped on receive"}, s.rx_dropped);
        v(Field{"rx_over_errors", "frames", "RX FIFO overruns of the controller"}, s.rx_over_errors);
    }
};

// The bench socket's TX-queue waits, counted from the socket's opening (the
// readiness probes included).
struct BenchTxSummary {
    std::uint64_t frames_sent = 0, frames_delayed_by_full_queue = 0, full_queue_waits = 0, frames_refused = 0;
    std::int64_t max_wait_us = 0;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"frames_sent", "frames", "frames the bench socket sent", fields::kMachine}, s.frames_sent);
        v(Field{"frames_delayed_by_full_queue", "frames", "frames that met a full TX queue at least once", fields::kMachine},
          s.frames_delayed_by_full_queue);
        v(Field{"full_queue_waits", "1", "ENOBUFS/EAGAIN answers waited out", fields::kMachine}, s.full_queue_waits);
        v(Field{"frames_refused", "frames", "frames still refused after the TX timeout", fields::kMachine},
          s.frames_refused);
        v(Field{"max_wait_us", "us", "the longest a frame waited for the queue", fields::kMachine}, s.max_wait_us);
    }
};

// --controller firmware: the emulated board, and its compute time in
// instructions (STATUS carries whole microseconds of the board's cycle
// counter; under -icount every instruction is 2^shift ns).
struct EmulatedBoardSummary {
    std::string machine, link;
    int icount_shift = 0;
    double virtual_ns_per_instruction = 0;
    std::optional<double> compute_us_mean;
    std::optional<std::uint16_t> compute_us_max;
    std::optional<double> instructions_per_update_mean, instructions_per_update_max, instructions_resolution;
    std::optional<std::string> label;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"machine", "", "the emulated machine"}, s.machine);
        v(Field{"link", "", "how the board reaches the bus"}, s.link);
        v(Field{"icount_shift", "1", "QEMU -icount shift: 2^shift ns of virtual time per instruction"}, s.icount_shift);
        v(Field{"virtual_ns_per_instruction", "ns", "virtual time per instruction"}, s.virtual_ns_per_instruction);
        v(Field{"compute_us_mean", "us", "mean compute time the board reported"}, s.compute_us_mean);
        v(Field{"compute_us_max", "us", "largest compute time the board reported"}, s.compute_us_max);
        v(Field{"instructions_per_update_mean", "instructions", "mean instructions per controller update"},
          s.instructions_per_update_mean);
        v(Field{"instructions_per_update_max", "instructions", "most instructions of one update"},
          s.instructions_per_update_max);
        v(Field{"instructions_resolution", "instructions", "half a microsecond's worth of instructions"},
          s.instructions_resolution);
        v(Field{"label", "", "what the instruction counts are and are not"}, s.label);
    }
};

// What carried the run (summary.json link): the interface as the kernel
// describes it at the start and the end, the bench socket's TX waits and,
// for --controller firmware, the emulated board.
struct LinkSummary {
    std::string interface;
    std::optional<std::string> kind;  // virtual, vcan, can, ...
    std::optional<unsigned> arphrd;
    std::optional<std::string> driver, bus_info;
    std::optional<LinkSnapshot> start, end;
    std::optional<BenchTxSummary> bench_tx;
    std::optional<EmulatedBoardSummary> emulated_board;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"interface", "", "the bus the run used"}, s.interface);
        v(Field{"kind", "", "link kind: virtual (in process), vcan, can, ..."}, s.kind);
        v(Field{"arphrd", "1", "link type (280: ARPHRD_CAN)"}, s.arphrd);
        v(Field{"driver", "", "the driver, or how an in-process bus runs the controller"}, s.driver);
        v(Field{"bus_info", "", "ethtool bus info"}, s.bus_info);
        v(Field{"start", "", "the interface at the start of the run"}, s.start);
        v(Field{"end", "", "the interface at the end of the run"}, s.end);
        v(Field{"bench_tx", "", "the bench socket's TX-queue waits"}, s.bench_tx);
        v(Field{"emulated_board", "", "the emulated flight board (--controller firmware)"}, s.emulated_board);
    }
};

// The relay identification as the controller reported it (CTRL_AUTOTUNE).
struct AutotuneRecord {
    std::optional<can::AutotuneState> state;  // the last one reported; none before the first report
    double Kp = 0, delay_s = 0, period_s = 0, done_at_s = -1, failed_at_s = -1;
    std::uint64_t frames = 0;
    void on_report(double t_s, const can::AutotuneReport& r);
};

// Whole-run figures of the rows, accumulated as they stream (signals.csv
// holds the rows themselves; nothing keeps them in memory).
struct RowStats {
    std::uint64_t cycles = 0;
    double last_t_s = 0;
    // The tracking MSEs cover rows with t in [mse_t0_s, mse_t1_s] (the
    // scenario's metrics_window_s; the whole run by default).
    double mse_t0_s = 0, mse_t1_s = 1e300;
    std::uint64_t mse_rows = 0;
    double sq_err_deg2[2] = {0, 0};    // roll, pitch (wrapped to +-180 deg)
    double sq_err_dps2[3] = {0, 0, 0};  // p, q against p*, q*; r against the yaw-rate reference
    double max_motor = 0;
    MotorChatter chatter;  // every row: the cycles - 1 changes between consecutive rows
    double band_lo = 0, band_hi = 1;  // of the latest row
    void add(const Row& r) {
        chatter.add(r);
        band_lo = r.band_lo;
        band_hi = r.band_hi;
        ++cycles;
        last_t_s = r.t_s;
        for (int i = 0; i < r.rotors; ++i) max_motor = std::max(max_motor, r.motor[i]);
        if (r.t_s < mse_t0_s || r.t_s > mse_t1_s) return;
        ++mse_rows;
        for (int a = 0; a < 2; ++a) {
            const double e = wrap_error_deg(r.euler_deg[a] - r.ref_deg[a]);
            sq_err_deg2[a] += e * e;
        }
        const double d[3] = {r.rate_dps[0] - r.rate_ref_dps[0], r.rate_dps[1] - r.rate_ref_dps[1],
                             r.rate_dps[2] - r.ref_deg[2]};
        for (int a = 0; a < 3; ++a) sq_err_dps2[a] += d[a] * d[a];
    }
};

// Sensor-to-command latency histogram of the summary: bin upper edges, us.
inline constexpr double kLatencyEdgesUs[] = {50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000,
                                             std::numeric_limits<double>::infinity()};
inline constexpr std::size_t kLatencyBins = std::size(kLatencyEdgesUs);

// What one run measured, in memory that does not grow with its length.
struct RunRecord {
    // Mean of the compute times the controller reported in STATUS, us (0
    // when none): summary.json's controller_compute_us_mean and the
    // emulated board's figure in the link block.
    [[nodiscard]] double compute_us_mean() const {
        return compute_reports > 0 ? static_cast<double>(compute_us_sum) / static_cast<double>(compute_reports) : 0.0;
    }
    // Frames' time on the wire over the simulated time, percent (worst-case
    // stuffing; set at the end of the run: summary.json protocol block).
    double bus_load_percent = 0;
    RowStats rows;
    // The blocks of summary.json the loop and the runner fill at the end.
    std::optional<PlantSolverSummary> plant_solver;
    std::optional<TelemetrySummary> telemetry;
    std::optional<ProtocolSummary> protocol;
    std::optional<LinkSummary> link;

    // Loop counters.
    std::uint64_t frames_tx = 0, frames_rx = 0;
    std::uint64_t deadline_misses = 0;  // lockstep: unanswered steps; realtime: bench overruns
    std::uint64_t missing_answers = 0;  // steps without both motor frames
    std::uint64_t late_frames = 0;      // answers to an earlier step
    std::uint64_t late_answers = 0;     // whole answers (both motor frames and STATUS) that came after their step, latency measured
    std::uint64_t duplicates = 0;       // a second answer to one step
    std::uint64_t controller_restarts = 0;  // boot announcements seen during the run
    std::uint64_t replayed_frames = 0;      // pure lockstep: bench frames sent again to a restarted controller
    std::uint64_t replay_mismatches = 0;    // its answers that differed from the logged ones
    std::uint64_t foreign_rx = 0, foreign_sent = 0, error_frames = 0;
    std::uint64_t unencodable_frames = 0;
    double first_unencodable_s = -1;
    CodecErrorCounts codec_errors;
    InjectedCounts injected;
    int max_consecutive_lost = 0;

    // Sensor set sent to last motor frame, per answer that arrived (on time,
    // or late and identified by its STATUS step echo): percentiles to 1 %
    // (stats::StreamingQuantiles) and the exact coarse histogram. Late
    // answers are in it so that a slow controller cannot look fast by
    // having its slow answers left out.
    stats::StreamingQuantiles latency_us;
    std::array<std::uint64_t, kLatencyBins> latency_bins{};
    stats::StreamingQuantiles period_lateness_us;  // realtime: start of each period after its deadline
    void add_latency(double us) {
        latency_us.add(us);
        std::size_t b = 0;
        while (us > kLatencyEdgesUs[b]) ++b;
        ++latency_bins[b];
    }

    // STATUS frames: the largest reported compute time, and the first time
    // a detection flag was up at or after the first injected fault.
    std::uint16_t max_compute_us = 0;
    std::uint64_t compute_us_sum = 0, compute_reports = 0;  // STATUS ST_ComputeTime, for the mean
    double first_fault_status_s = -1;
    AutotuneRecord autotune;

    // First injected CAN or sensor fault: known from the scenario before the
    // run starts (infinity without one).
    double fault_start_s = std::numeric_limits<double>::infinity();
    double wall_s = 0;
    std::int64_t max_rss_kB = 0;  // peak RSS of the bench process at the end (getrusage)
    std::vector<std::string> warnings;
    std::vector<std::pair<std::string, std::string>> realtime_options;  // what was asked, and what happened

    // Only STATUS flags that signal a detected problem (not output saturation).
    static constexpr std::uint8_t kDetectionFlags = 0x3F;
    void on_status(double t_s, const can::Status& s) {
        max_compute_us = std::max(max_compute_us, s.compute_time_us);
        if (!can::is_boot_announcement(s)) {
            compute_us_sum += s.compute_time_us;
            ++compute_reports;
        }
        if ((s.faults & kDetectionFlags) != 0 && first_fault_status_s < 0 && t_s + 1e-9 >= fault_start_s) {
            first_fault_status_s = t_s;
        }
    }
    void on_unencodable(double t_s) {
        if (unencodable_frames++ == 0) first_unencodable_s = t_s;
    }
};

inline void AutotuneRecord::on_report(double t_s, const can::AutotuneReport& r) {
    ++frames;
    state = r.state;
    if (r.state == can::AutotuneState::kDone && done_at_s < 0) {
        done_at_s = t_s;
        Kp = r.Kp;
        delay_s = r.delay_s;
        period_s = r.period_s;
    }
    if (r.state == can::AutotuneState::kFailed && failed_at_s < 0) failed_at_s = t_s;
}

}  // namespace hilbench::bench
