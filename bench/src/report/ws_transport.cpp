#include "report/ws_transport.hpp"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <map>
#include <thread>

namespace hilbench::bench::live {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
}  // namespace

struct WsTransport::Impl {
    Server ws;
    Handlers h;
    std::thread thread;
    unsigned port = 0;
    ConnectionId next_id = 1;
    std::map<Hdl, ConnectionId, std::owner_less<Hdl>> ids;
    std::map<ConnectionId, Hdl> hdls;
    std::vector<std::unique_ptr<asio::steady_timer>> timers;

    ConnectionId id_of(Hdl hdl) {
        auto it = ids.find(hdl);
        if (it != ids.end()) return it->second;
        const ConnectionId id = next_id++;
        ids[hdl] = id;
        hdls[id] = hdl;
        return id;
    }
    void forget(Hdl hdl) {
        auto it = ids.find(hdl);
        if (it == ids.end()) return;
        hdls.erase(it->second);
        ids.erase(it);
    }
    void tick(asio::steady_timer& t, std::chrono::milliseconds period, const std::function<bool()>& f) {
        t.expires_after(period);
        t.async_wait([this, &t, period, f](const asio::error_code& ec) {
            if (!ec && f()) tick(t, period, f);
        });
    }
};

std::unique_ptr<WsTransport> WsTransport::listen(const std::string& host, unsigned port, std::size_t max_message_bytes,
                                                 Handlers handlers, std::string& error) {
    std::unique_ptr<WsTransport> t(new WsTransport());
    t->impl_ = std::make_unique<Impl>();
    Impl& im = *t->impl_;
    im.h = std::move(handlers);
    Server& ws = im.ws;
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    asio::error_code ec;
    ws.init_asio(ec);
    if (!ec) {
        ws.set_reuse_addr(false);  // a port another server holds is an error, not shared
        ws.set_max_message_size(max_message_bytes);
        ws.set_max_http_body_size(max_message_bytes);
        ws.set_validate_handler([&im](Hdl hdl) {
            auto con = im.ws.get_con_from_hdl(hdl);
            std::string chosen;
            int status = 400;
            if (!im.h.validate(im.id_of(hdl), con->get_requested_subprotocols(), chosen, status)) {
                con->set_status(static_cast<websocketpp::http::status_code::value>(status));
                return false;
            }
            con->select_subprotocol(chosen);
            return true;
        });
        ws.set_open_handler([&im](Hdl hdl) { im.h.open(im.id_of(hdl)); });
        ws.set_close_handler([&im](Hdl hdl) {
            auto con = im.ws.get_con_from_hdl(hdl);
            const bool too_big = con->get_local_close_code() == websocketpp::close::status::message_too_big;
            im.h.close(im.id_of(hdl), too_big);
            im.forget(hdl);
        });
        ws.set_fail_handler([&im](Hdl hdl) {
            auto con = im.ws.get_con_from_hdl(hdl);
            im.h.failed(im.id_of(hdl), static_cast<int>(con->get_response_code()));
            im.forget(hdl);
        });
        ws.set_message_handler([&im](Hdl hdl, Server::message_ptr m) {
            im.h.message(im.id_of(hdl), m->get_opcode() != websocketpp::frame::opcode::text, m->get_payload());
        });
        const asio::ip::address addr = asio::ip::make_address(host, ec);
        if (!ec) ws.listen(asio::ip::tcp::endpoint(addr, static_cast<unsigned short>(port)), ec);
    }
    if (!ec) ws.start_accept(ec);
    if (ec) {
        error = ec.message();
        return nullptr;
    }
    const asio::ip::tcp::endpoint bound = ws.get_local_endpoint(ec);
    im.port = ec ? port : bound.port();
    return t;
}

WsTransport::~WsTransport() { stop(); }

unsigned WsTransport::port() const { return impl_->port; }

void WsTransport::run() {
    Impl& im = *impl_;
    im.thread = std::thread([&im] {
        for (;;) {
            try {
                im.ws.run();
                return;
            } catch (const std::exception&) {
                // A connection's failure must not end the server; run again.
            }
        }
    });
}

void WsTransport::post(std::function<void()> f) { asio::post(impl_->ws.get_io_service(), std::move(f)); }

void WsTransport::every(std::chrono::milliseconds period, std::function<bool()> f) {
    Impl& im = *impl_;
    im.timers.push_back(std::make_unique<asio::steady_timer>(im.ws.get_io_service()));
    im.tick(*im.timers.back(), period, f);
}

bool WsTransport::send(ConnectionId c, const std::string& data, bool binary) {
    auto it = impl_->hdls.find(c);
    if (it == impl_->hdls.end()) return false;
    asio::error_code ec;
    impl_->ws.send(it->second, data, binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text, ec);
    return !ec;
}

std::size_t WsTransport::buffered(ConnectionId c) const {
    auto it = impl_->hdls.find(c);
    if (it == impl_->hdls.end()) return 0;
    asio::error_code ec;
    auto con = impl_->ws.get_con_from_hdl(it->second, ec);
    return ec ? 0 : con->get_buffered_amount();
}

void WsTransport::close(ConnectionId c, const std::string& reason) {
    auto it = impl_->hdls.find(c);
    if (it == impl_->hdls.end()) return;
    asio::error_code ec;
    impl_->ws.close(it->second, websocketpp::close::status::going_away, reason, ec);
}

void WsTransport::stop_listening() {
    asio::error_code ec;
    impl_->ws.stop_listening(ec);
    for (auto& t : impl_->timers) t->cancel();
}

void WsTransport::stop() {
    if (!impl_ || !impl_->thread.joinable()) return;
    impl_->ws.stop();
    impl_->thread.join();
}

}  // namespace hilbench::bench::live
