// Built as C++17 (see ws_transport.hpp).
#define ASIO_STANDALONE
#include "app/bridge/foxglove/ws_transport.hpp"

#include <map>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace robot::bridge {

namespace {
// websocketpp's default asio config, with its logging off (robotd reports counters instead) and a
// small limit on what a client may send (subscriptions, teleoperation commands).
struct Config : websocketpp::config::asio {
  static const websocketpp::log::level elog_level = websocketpp::log::elevel::none;
  static const websocketpp::log::level alog_level = websocketpp::log::alevel::none;
  static const size_t max_message_size = 1 << 20;
};
using Server = websocketpp::server<Config>;
}  // namespace

struct WsTransport::Impl {
  WsHandlers h;
  std::string subprotocol;
  unsigned tick_ms;
  Server server;
  std::map<ClientId, websocketpp::connection_hdl> clients;
  std::map<websocketpp::connection_hdl, ClientId, std::owner_less<websocketpp::connection_hdl>> ids;
  ClientId next_id = 1;
  int bound_port = 0;

  void tick() {
    if (h.on_tick) h.on_tick();
    server.set_timer(tick_ms, [this](const websocketpp::lib::error_code& ec) {
      if (!ec) tick();
    });
  }
  Server::connection_ptr connection(ClientId c) const {
    auto it = clients.find(c);
    if (it == clients.end()) return nullptr;
    websocketpp::lib::error_code ec;
    auto con = const_cast<Server&>(server).get_con_from_hdl(it->second, ec);
    return ec ? nullptr : con;
  }
};

WsTransport::WsTransport(WsHandlers handlers, std::string subprotocol, unsigned tick_ms) : impl_(new Impl) {
  Impl& m = *impl_;
  m.h = std::move(handlers);
  m.subprotocol = std::move(subprotocol);
  m.tick_ms = tick_ms;
  m.server.init_asio();
  m.server.set_reuse_addr(true);
  // Only clients that speak the protocol: the handshake selects it or refuses the connection.
  m.server.set_validate_handler([this](websocketpp::connection_hdl hdl) {
    Impl& i = *impl_;
    auto con = i.server.get_con_from_hdl(hdl);
    for (const std::string& p : con->get_requested_subprotocols())
      if (p == i.subprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    return false;
  });
  m.server.set_open_handler([this](websocketpp::connection_hdl hdl) {
    Impl& i = *impl_;
    const ClientId id = i.next_id++;
    i.clients[id] = hdl;
    i.ids[hdl] = id;
    if (i.h.on_open) i.h.on_open(id);
  });
  m.server.set_close_handler([this](websocketpp::connection_hdl hdl) {
    Impl& i = *impl_;
    auto it = i.ids.find(hdl);
    if (it == i.ids.end()) return;
    const ClientId id = it->second;
    i.ids.erase(it);
    i.clients.erase(id);
    if (i.h.on_close) i.h.on_close(id);
  });
  m.server.set_fail_handler([](websocketpp::connection_hdl) {});
  m.server.set_message_handler([this](websocketpp::connection_hdl hdl, Server::message_ptr msg) {
    Impl& i = *impl_;
    auto it = i.ids.find(hdl);
    if (it == i.ids.end()) return;
    const std::string& p = msg->get_payload();
    // A handler that throws on a client's message costs that client its connection, never the
    // server thread (an exception out of run() would end robotd).
    try {
      if (msg->get_opcode() == websocketpp::frame::opcode::text) {
        if (i.h.on_text) i.h.on_text(it->second, p);
      } else if (i.h.on_binary) {
        i.h.on_binary(it->second, reinterpret_cast<const std::uint8_t*>(p.data()), p.size());
      }
    } catch (const std::exception&) {
      websocketpp::lib::error_code ec;
      i.server.close(hdl, websocketpp::close::status::internal_endpoint_error, "bad message", ec);
    }
  });
}

WsTransport::~WsTransport() = default;

std::string WsTransport::listen(const std::string& address, int port) {
  websocketpp::lib::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(address, ec);
  if (ec) return "'" + address + "' is not an address: " + ec.message();
  impl_->server.listen(asio::ip::tcp::endpoint(addr, static_cast<unsigned short>(port)), ec);
  if (ec) return "cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message();
  impl_->server.start_accept(ec);
  if (ec) return "cannot accept on " + address + ":" + std::to_string(port) + ": " + ec.message();
  asio::error_code aec;
  const auto ep = impl_->server.get_local_endpoint(aec);
  impl_->bound_port = aec ? port : ep.port();
  return {};
}

int WsTransport::port() const { return impl_->bound_port; }

void WsTransport::run() {
  impl_->tick();
  impl_->server.run();
}

void WsTransport::stop() {
  // Posted to the server thread: the connection table belongs to it.
  asio::post(impl_->server.get_io_service(), [this] {
    Impl& i = *impl_;
    websocketpp::lib::error_code ec;
    i.server.stop_listening(ec);
    for (auto& [id, hdl] : i.clients) i.server.close(hdl, websocketpp::close::status::going_away, "robotd stops", ec);
    // Let the close frames go out before the loop ends (a client then sees 1001, not a bare EOF).
    i.server.set_timer(200, [this](const websocketpp::lib::error_code&) { impl_->server.stop(); });
  });
}

bool WsTransport::send_text(ClientId c, const std::string& text) {
  websocketpp::lib::error_code ec;
  auto it = impl_->clients.find(c);
  if (it == impl_->clients.end()) return false;
  impl_->server.send(it->second, text, websocketpp::frame::opcode::text, ec);
  return !ec;
}

bool WsTransport::send_binary(ClientId c, const std::uint8_t* data, std::size_t size) {
  websocketpp::lib::error_code ec;
  auto it = impl_->clients.find(c);
  if (it == impl_->clients.end()) return false;
  impl_->server.send(it->second, data, size, websocketpp::frame::opcode::binary, ec);
  return !ec;
}

std::size_t WsTransport::buffered_bytes(ClientId c) const {
  auto con = impl_->connection(c);
  return con ? con->get_buffered_amount() : 0;
}

void WsTransport::close(ClientId c, const std::string& reason) {
  auto it = impl_->clients.find(c);
  if (it == impl_->clients.end()) return;
  websocketpp::lib::error_code ec;
  impl_->server.close(it->second, websocketpp::close::status::policy_violation, reason, ec);
}

}  // namespace robot::bridge
