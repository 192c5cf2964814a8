#pragma once
// The transport interface shared by the SocketCAN implementation and the
// in-process virtual bus. Errors are values, not exceptions, so that the
// bench can count and report them per cycle.
#include <chrono>
#include <cstdint>
#include <string>

#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::can {

enum class TransportStatus : std::uint8_t {
    kOk = 0,
    kTimeout,           // nothing arrived before the deadline
    kNoSuchInterface,   // the interface name does not exist
    kBadInterfaceName,  // empty, too long (IFNAMSIZ) or otherwise invalid
    kNotCan,            // the interface exists but is not a CAN device
    kNetworkDown,       // ENETDOWN: the interface went down
    kTxBufferFull,      // ENOBUFS / EAGAIN on send
    kFrameTooLong,      // payload does not fit the frame kind or the MTU
    kShortRead,         // the kernel returned less than a whole frame
    kErrorFrame,        // a CAN error frame was received (see RxMeta::error_class)
    kPermission,        // EPERM / EACCES
    kSystemError,       // any other errno; see Transport::last_error()
};

const char* to_string(TransportStatus s) noexcept;

// Error frame classes, decoded from the CAN_ERR_* bits of an error frame.
struct ErrorFrameInfo {
    bool tx_timeout = false;
    bool lost_arbitration = false;
    bool controller_problem = false;  // see error_passive / warning flags
    bool error_warning = false;
    bool error_passive = false;
    bool protocol_violation = false;
    bool transceiver = false;
    bool no_ack = false;
    bool bus_off = false;
    bool bus_error = false;
    bool restarted = false;
    std::uint8_t tx_error_count = 0;
    std::uint8_t rx_error_count = 0;
    std::uint32_t raw_class = 0;  // the raw CAN_ERR_* class bits
};

struct RxMeta {
    // Receive time on CLOCK_REALTIME, from SO_TIMESTAMPNS (or the hardware
    // stamp when the adapter provides one), in nanoseconds since the epoch.
    std::int64_t timestamp_ns = 0;
    bool hardware_timestamp = false;
    ErrorFrameInfo error{};  // valid when receive() returned kErrorFrame
};

class Transport {
public:
    virtual ~Transport() = default;
    Transport() = default;
    Transport(const Transport&) = delete;
    Transport& operator=(const Transport&) = delete;

    virtual TransportStatus send(const Frame& frame) = 0;
    // Waits at most `timeout` for one frame (0 = poll once).
    virtual TransportStatus receive(Frame& frame, RxMeta& meta, std::chrono::microseconds timeout) = 0;
    // Human-readable detail of the last failure (names the call and errno).
    [[nodiscard]] virtual const std::string& last_error() const = 0;
    [[nodiscard]] virtual const std::string& name() const = 0;
    // True when a frame is already waiting, so that receive(..., 0) returns
    // it at once; false when none is, or when the transport cannot tell
    // without a system call (a socket). A caller that would otherwise read
    // the clock to size its wait can skip that read (a clock read costs
    // about 30 ns in a paravirtualised guest, and the in-process loop made
    // about 28 a period).
    [[nodiscard]] virtual bool frame_waiting() const { return false; }
};

}  // namespace hilbench::can
