#pragma once
// A WebSocket server on one thread (websocketpp over standalone Asio). Everything — accepting,
// reading, the handlers, the periodic tick — runs on the thread that calls run(), so the protocol
// layer above needs no locks. This header is C++17 and free of websocketpp: Debian's websocketpp
// 0.8 does not compile as C++20, so only ws_transport.cpp is built as C++17.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace robot::bridge {

using ClientId = std::uint64_t;

struct WsHandlers {
  std::function<void(ClientId)> on_open;
  std::function<void(ClientId)> on_close;
  std::function<void(ClientId, const std::string&)> on_text;
  std::function<void(ClientId, const std::uint8_t*, std::size_t)> on_binary;
  std::function<void()> on_tick;  // every tick_ms, on the server thread
};

class WsTransport {
 public:
  WsTransport(WsHandlers handlers, std::string subprotocol, unsigned tick_ms);
  ~WsTransport();
  WsTransport(const WsTransport&) = delete;
  WsTransport& operator=(const WsTransport&) = delete;

  // Binds address:port (SO_REUSEADDR); empty or why not. Before run().
  std::string listen(const std::string& address, int port);
  int port() const;  // the bound port (useful with port 0)
  void run();        // serves until stop(); call on the server's thread
  void stop();       // any thread: closes every connection and makes run() return

  // Server thread only. False if the client is gone or the frame could not be queued.
  bool send_text(ClientId c, const std::string& text);
  bool send_binary(ClientId c, const std::uint8_t* data, std::size_t size);
  // Bytes queued to the client and not yet written to its socket (a slow client's backlog).
  std::size_t buffered_bytes(ClientId c) const;
  void close(ClientId c, const std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robot::bridge
