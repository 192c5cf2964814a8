#include "report/live.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "report/ws_transport.hpp"

namespace hilbench::bench::live {

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr auto kDrainEvery = std::chrono::milliseconds(2);
constexpr int kHttpServiceUnavailable = 503;
constexpr int kHttpBadRequest = 400;

struct Queued {
    telemetry::Channel channel;
    std::uint64_t log_ns;
    std::string data;
};

struct Client {
    std::map<std::uint32_t, std::size_t> subscriptions;  // subscription id -> channel index
};

using Id = WsTransport::ConnectionId;

}  // namespace

struct Server::Impl {
    std::unique_ptr<WsTransport> t;
    std::string scenario;
    unsigned port = 0;

    std::mutex queue_mutex;  // publish() against the server thread
    std::deque<Queued> queue;
    std::uint64_t published = 0, dropped_full = 0;  // under queue_mutex: publish() takes one lock

    std::map<Id, Client> clients;  // the server thread's
    std::atomic<std::size_t> client_count{0};
    std::atomic<std::uint64_t> subscriptions{0};        // ever made
    std::atomic<std::int64_t> last_subscribe_ns{0};     // steady clock
    mutable std::mutex summary_mutex;  // s: counted on the server thread and in publish(), read by summary()
    LiveSummary s;

    void count(std::uint64_t LiveSummary::*field) {
        std::lock_guard<std::mutex> g(summary_mutex);
        ++(s.*field);
    }
    std::set<Id> admitted;  // handshakes accepted and not yet closed: what the client limit counts
    bool validate(Id c, const std::vector<std::string>& subprotocols, std::string& chosen, int& status);
    void open(Id c);
    void on_message(Id c, bool binary, const std::string& payload);
    void subscribe(Id c, Client& client, const nlohmann::json& j);
    void status(Id c, int level, const std::string& message);
    void drain();
};

bool parse_address(const std::string& text, std::string& host, unsigned& port, std::string& error) {
    const std::size_t colon = text.rfind(':');
    const std::string expected = " (expected ADDR:PORT, e.g. 127.0.0.1:8765, 0.0.0.0:8765 or [::1]:8765)";
    if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size() || text.size() - colon - 1 > 5) {
        error = "--live '" + text + "': no ADDR:PORT" + expected;
        return false;
    }
    host = text.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
    unsigned long p = 0;
    for (std::size_t i = colon + 1; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') {
            error = "--live '" + text + "': the port is not a number" + expected;
            return false;
        }
        p = p * 10 + static_cast<unsigned long>(text[i] - '0');
    }
    if (p > 65535) {
        error = "--live '" + text + "': port " + std::to_string(p) + " is past 65535" + expected;
        return false;
    }
    const bool v4 = host.find_first_not_of("0123456789.") == std::string::npos && !host.empty();
    const bool v6 = host.find_first_not_of("0123456789abcdefABCDEF:.") == std::string::npos && host.find(':') != std::string::npos;
    if (!v4 && !v6) {
        error = "--live '" + text + "': '" + host + "' is not an IP address" + expected;
        return false;
    }
    port = static_cast<unsigned>(p);
    return true;
}

std::unique_ptr<Server> Server::start(const std::string& address, const std::string& scenario, std::string& error) {
    std::string host;
    unsigned port = 0;
    if (!parse_address(address, host, port, error)) return nullptr;
    std::unique_ptr<Server> srv(new Server());
    srv->impl_ = std::make_unique<Impl>();
    Impl& im = *srv->impl_;
    im.scenario = scenario;
    WsTransport::Handlers h;
    h.validate = [&im](Id c, const std::vector<std::string>& p, std::string& chosen, int& st) {
        return im.validate(c, p, chosen, st);
    };
    h.open = [&im](Id c) { im.open(c); };
    h.close = [&im](Id c, bool too_big) {
        if (too_big) im.count(&LiveSummary::refused_too_big);
        im.clients.erase(c);
        im.admitted.erase(c);
        im.client_count.store(im.clients.size());
    };
    h.failed = [&im](Id c, int http_status) {
        im.admitted.erase(c);
        if (http_status != kHttpServiceUnavailable) im.count(&LiveSummary::refused_handshake);
    };
    h.message = [&im](Id c, bool binary, const std::string& payload) { im.on_message(c, binary, payload); };
    std::string why;
    im.t = WsTransport::listen(host, port, kMaxClientMessage, std::move(h), why);
    if (!im.t) {
        error = "--live " + address + ": " + why + " (expected a free port on an address of this machine)";
        return nullptr;
    }
    im.port = im.t->port();
    im.s.address = (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" + std::to_string(im.port);
    im.t->every(kDrainEvery, [&im] {
        im.drain();
        return true;
    });
    im.t->run();
    return srv;
}

Server::~Server() { stop(); }

unsigned Server::port() const { return impl_->port; }

LiveSummary Server::summary() const {
    LiveSummary out;
    {
        std::lock_guard<std::mutex> g(impl_->summary_mutex);
        out = impl_->s;
    }
    std::lock_guard<std::mutex> g(impl_->queue_mutex);
    out.messages_published = impl_->published;
    out.dropped_queue_full = impl_->dropped_full;
    return out;
}

void Server::publish(telemetry::Channel c, std::uint64_t log_ns, const char* data, std::size_t n) {
    Impl& im = *impl_;
    std::lock_guard<std::mutex> g(im.queue_mutex);
    if (im.queue.size() >= kQueueMessages) {
        im.queue.pop_front();  // oldest first: a person watching wants the present
        ++im.dropped_full;
    }
    im.queue.push_back({c, log_ns, std::string(data, n)});
    ++im.published;
}

bool Server::wait_for_subscriber(double timeout_s, const std::atomic<bool>& stop) {
    using namespace std::chrono;
    const auto deadline = steady_clock::now() + duration<double>(timeout_s);
    while (steady_clock::now() < deadline && !stop.load()) {
        const std::int64_t last = impl_->last_subscribe_ns.load();
        const std::int64_t now = duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
        if (impl_->subscriptions.load() > 0 && static_cast<double>(now - last) * 1e-9 >= kSettle_s) return true;
        std::this_thread::sleep_for(milliseconds(10));
    }
    return impl_->subscriptions.load() > 0;
}

void Server::stop() {
    if (!impl_ || !impl_->t) return;
    Impl& im = *impl_;
    // On the server's thread: the last messages out, every connection
    // closed (going away), the acceptor shut.
    im.t->post([&im] {
        im.drain();
        im.t->stop_listening();
        for (const auto& [c, client] : im.clients) im.t->close(c, "the run has ended");
    });
    // The closes' handshakes take a round trip; a client that does not
    // answer is cut when the thread ends.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (im.client_count.load() > 0 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    im.t->stop();
    im.t.reset();
}

bool Server::Impl::validate(Id c, const std::vector<std::string>& subprotocols, std::string& chosen, int& status) {
    if (admitted.size() >= static_cast<std::size_t>(kMaxClients)) {
        count(&LiveSummary::refused_too_many_clients);
        status = kHttpServiceUnavailable;
        return false;
    }
    for (const std::string& p : subprotocols) {
        if (p == kSubprotocol) {
            chosen = p;
            admitted.insert(c);
            return true;
        }
    }
    status = kHttpBadRequest;  // counted by the failed handler
    return false;
}

void Server::Impl::status(Id c, int level, const std::string& message) {
    t->send(c, nlohmann::json{{"op", "status"}, {"level", level}, {"message", message}}.dump(), false);
}

void Server::Impl::open(Id c) {
    clients[c] = Client{};
    client_count.store(clients.size());
    {
        std::lock_guard<std::mutex> g(summary_mutex);
        ++s.connections;
        s.max_clients_at_once = std::max<std::uint64_t>(s.max_clients_at_once, clients.size());
    }
    const nlohmann::json info = {{"op", "serverInfo"},
                                 {"name", "hilbench"},
                                 {"capabilities", nlohmann::json::array()},
                                 {"supportedEncodings", nlohmann::json::array({"json"})},
                                 {"metadata", {{"scenario", scenario}}}};
    t->send(c, info.dump(), false);
    nlohmann::json channels = nlohmann::json::array();
    for (std::size_t i = 0; i < telemetry::kChannels; ++i) {
        const telemetry::ChannelDef& d = telemetry::channel(i);
        channels.push_back({{"id", i + 1},
                            {"topic", d.topic},
                            {"encoding", "json"},
                            {"schemaName", d.schema_name},
                            {"schema", telemetry::json_schema(d)},
                            {"schemaEncoding", "jsonschema"}});
    }
    t->send(c, nlohmann::json{{"op", "advertise"}, {"channels", channels}}.dump(), false);
}

void Server::Impl::on_message(Id c, bool binary, const std::string& payload) {
    auto it = clients.find(c);
    if (it == clients.end()) return;
    if (binary) {
        count(&LiveSummary::refused_binary);
        return status(c, 2, "binary client messages are not offered (no clientPublish capability)");
    }
    const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
        count(&LiveSummary::refused_bad_json);
        return status(c, 2, "expected a JSON object with a string \"op\"");
    }
    const std::string op = j["op"];
    if (op == "subscribe") return subscribe(c, it->second, j);
    if (op == "unsubscribe") {
        if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
            count(&LiveSummary::refused_bad_subscription);
            return status(c, 2, "unsubscribe: expected \"subscriptionIds\": [...]");
        }
        for (const auto& id : j["subscriptionIds"]) {
            if (id.is_number_unsigned()) it->second.subscriptions.erase(id.get<std::uint32_t>());
        }
        return;
    }
    count(&LiveSummary::refused_unknown_op);
    status(c, 2, "unknown op '" + op.substr(0, 64) + "' (this server offers subscribe and unsubscribe)");
}

void Server::Impl::subscribe(Id c, Client& client, const nlohmann::json& j) {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
        count(&LiveSummary::refused_bad_subscription);
        return status(c, 2, "subscribe: expected \"subscriptions\": [{\"id\": ..., \"channelId\": ...}]");
    }
    for (const auto& sub : j["subscriptions"]) {
        const bool ok = sub.is_object() && sub.contains("id") && sub["id"].is_number_unsigned() &&
                        sub["id"].get<std::uint64_t>() <= 0xFFFFFFFFu && sub.contains("channelId") &&
                        sub["channelId"].is_number_unsigned() && sub["channelId"].get<std::uint64_t>() >= 1 &&
                        sub["channelId"].get<std::uint64_t>() <= telemetry::kChannels;
        if (!ok) {
            count(&LiveSummary::refused_bad_subscription);
            status(c, 2, "subscribe: no such channel (the advertised ids are 1-" + std::to_string(telemetry::kChannels) + ")");
            continue;
        }
        client.subscriptions[sub["id"].get<std::uint32_t>()] = sub["channelId"].get<std::size_t>() - 1;
        last_subscribe_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::steady_clock::now().time_since_epoch())
                                    .count());
        subscriptions.fetch_add(1);
    }
}

void Server::Impl::drain() {
    std::deque<Queued> batch;
    {
        std::lock_guard<std::mutex> g(queue_mutex);
        batch.swap(queue);
    }
    std::uint64_t sent = 0, slow = 0;
    std::string frame;
    for (const Queued& q : batch) {
        const auto ci = static_cast<std::size_t>(q.channel);
        for (auto& [c, client] : clients) {
            for (const auto& [sub_id, ch] : client.subscriptions) {
                if (ch != ci) continue;
                if (t->buffered(c) > kMaxClientBacklog) {
                    ++slow;
                    continue;
                }
                // Message Data: opcode 1, subscription id (u32 LE), timestamp (u64 LE, ns), payload.
                frame.assign(1, '\x01');
                char b[12];
                std::memcpy(b, &sub_id, 4);
                std::memcpy(b + 4, &q.log_ns, 8);
                frame.append(b, 12);
                frame += q.data;
                if (t->send(c, frame, true)) ++sent;
            }
        }
    }
    std::lock_guard<std::mutex> g(summary_mutex);
    s.messages_sent += sent;
    s.dropped_slow_client += slow;
}

}  // namespace hilbench::bench::live
