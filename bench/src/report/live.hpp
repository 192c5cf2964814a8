#pragma once
// `hilbench run --live ADDR:PORT`: the run's telemetry channels
// (channels.hpp) served over the Foxglove WebSocket protocol
// (subprotocol foxglove.websocket.v1: serverInfo, advertise with a JSON
// schema per channel, subscribe/unsubscribe, binary message frames of
// opcode 1, subscription id, timestamp in ns, payload), for Foxglove or any
// client of the protocol to watch the run as it flies.
//
// Publishing never waits: publish() copies the message into a bounded queue
// (oldest dropped first when it is full, counted) and returns; the server's
// own thread drains the queue into the subscribed clients, and skips a
// client whose socket is still holding kMaxClientBacklog bytes (counted per
// message). A client message that is not what the protocol allows (not
// JSON, an unknown op, a subscription to a channel that does not exist, a
// frame over kMaxClientMessage bytes, binary data) is answered with a
// status error or the connection is closed, and counted; past kMaxClients
// connections a new one is refused at the handshake (HTTP 503), counted.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "report/channels.hpp"
#include "run_record.hpp"

namespace hilbench::bench::live {

inline constexpr std::size_t kQueueMessages = 65536;            // messages waiting for the server thread
inline constexpr std::size_t kMaxClientBacklog = 8u << 20;      // bytes a client's socket may hold unsent
inline constexpr std::size_t kMaxClientMessage = 64u << 10;     // bytes of one client message
inline constexpr int kMaxClients = 16;

// "ADDR:PORT" (an IPv4 or IPv6 address, [v6]:port accepted) into its parts;
// false and a message naming what was expected.
bool parse_address(const std::string& text, std::string& host, unsigned& port, std::string& error);

class Server {
public:
    // Binds and listens (a port in use, or an address that is not this
    // machine's, is an error here, before the run starts); the server's
    // thread then accepts clients until stop().
    static std::unique_ptr<Server> start(const std::string& address, const std::string& scenario, std::string& error);
    ~Server();  // stop()
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    // Any thread: one message on a channel, log_ns its timestamp.
    void publish(telemetry::Channel c, std::uint64_t log_ns, const char* data, std::size_t n);
    // Blocks until a client has subscribed and its subscriptions have
    // settled (none new for kSettle), or timeout_s passes, or stop: true
    // when a client is watching.
    bool wait_for_subscriber(double timeout_s, const std::atomic<bool>& stop);
    static constexpr double kSettle_s = 0.25;
    // Sends what is queued, closes every connection, ends the thread.
    void stop();
    // The port bound (the one asked for, or the kernel's choice for port 0).
    [[nodiscard]] unsigned port() const;
    [[nodiscard]] LiveSummary summary() const;

    struct Impl;

private:
    Server() = default;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hilbench::bench::live
