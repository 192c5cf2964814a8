#pragma once
// The WebSocket server under `hilbench run --live` (live.hpp): Debian's
// websocketpp on standalone asio, behind an interface of the standard
// library alone. websocketpp 0.8.2's headers compile as C++17 only, so
// ws_transport.cpp is the one file built as C++17; this header is valid in
// both. Everything the protocol means lives in live.cpp.
//
// Threading: one server thread runs every handler and every timer; send,
// buffered and close are for that thread (a handler, a timer or post()).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hilbench::bench::live {

class WsTransport {
public:
    using ConnectionId = std::uint64_t;
    struct Handlers {
        // The handshake: true and the subprotocol to select, or false and
        // the HTTP status to refuse with.
        std::function<bool(ConnectionId, const std::vector<std::string>& subprotocols, std::string& chosen,
                           int& http_status)>
            validate;
        std::function<void(ConnectionId)> open;
        std::function<void(ConnectionId, bool too_big)> close;  // too_big: closed for a message over the limit
        std::function<void(ConnectionId, int http_status)> failed;  // a handshake that did not complete
        std::function<void(ConnectionId, bool binary, const std::string& payload)> message;
    };

    // Binds host:port and starts accepting (not yet serving: run()).
    // nullptr and a message when the address cannot be bound.
    static std::unique_ptr<WsTransport> listen(const std::string& host, unsigned port, std::size_t max_message_bytes,
                                               Handlers handlers, std::string& error);
    ~WsTransport();  // stop()
    WsTransport(const WsTransport&) = delete;
    WsTransport& operator=(const WsTransport&) = delete;

    [[nodiscard]] unsigned port() const;
    // Starts the server thread.
    void run();
    // f on the server thread, now (post) or every period until it returns false.
    void post(std::function<void()> f);
    void every(std::chrono::milliseconds period, std::function<bool()> f);
    // Server thread only.
    bool send(ConnectionId c, const std::string& data, bool binary);
    [[nodiscard]] std::size_t buffered(ConnectionId c) const;
    void close(ConnectionId c, const std::string& reason);
    void stop_listening();
    // Ends the server thread (after the closes posted before it have gone out).
    void stop();

    struct Impl;

private:
    WsTransport() = default;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hilbench::bench::live
