#include "cell/foxglove/client.hpp"

#include <nlohmann/json.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <set>
#include <thread>

#include "cell/foxglove/server.hpp"

namespace cell::foxglove {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;
using json = nlohmann::json;

struct SubscribeAllClient::Impl {
  WsClient ws;
  websocketpp::connection_hdl hdl;
  std::thread thread;
  std::atomic<bool> open{false};
  std::atomic<uint64_t> channels{0}, messages{0}, bytes{0};
  std::set<uint32_t> subscribed;  // the client's thread only
  uint32_t next_subscription = 1;
};

SubscribeAllClient::SubscribeAllClient(const std::string& url) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.ws.clear_access_channels(websocketpp::log::alevel::all);
  d.ws.clear_error_channels(websocketpp::log::elevel::all);
  d.ws.init_asio();
  d.ws.set_open_handler([&d](websocketpp::connection_hdl) { d.open = true; });
  d.ws.set_close_handler([&d](websocketpp::connection_hdl) { d.open = false; });
  d.ws.set_fail_handler([&d](websocketpp::connection_hdl) { d.open = false; });
  d.ws.set_message_handler([&d](websocketpp::connection_hdl h, WsClient::message_ptr m) {
    if (m->get_opcode() == websocketpp::frame::opcode::binary) {
      ++d.messages;
      d.bytes += m->get_payload().size();
      return;
    }
    json j = json::parse(m->get_payload(), nullptr, false);
    if (j.is_discarded() || j.value("op", "") != "advertise") return;
    json subs = json::array();
    for (const auto& ch : j["channels"]) {
      const auto id = ch.value("id", 0u);
      if (!d.subscribed.insert(id).second) continue;
      subs.push_back({{"id", d.next_subscription++}, {"channelId", id}});
    }
    if (subs.empty()) return;
    d.channels = d.subscribed.size();
    websocketpp::lib::error_code ec;
    d.ws.send(h, json{{"op", "subscribe"}, {"subscriptions", subs}}.dump(), websocketpp::frame::opcode::text, ec);
  });
  websocketpp::lib::error_code ec;
  auto con = d.ws.get_connection(url, ec);
  if (ec) throw ServerError("foxglove client: " + url + ": " + ec.message());
  con->add_subprotocol("foxglove.websocket.v1", ec);
  d.hdl = con->get_handle();
  d.ws.connect(con);
  d.thread = std::thread([&d] {
    try {
      d.ws.run();
    } catch (const std::exception&) {
      d.open = false;
    }
  });
}

SubscribeAllClient::~SubscribeAllClient() { close(); }

bool SubscribeAllClient::connected() const { return impl_->open; }
uint64_t SubscribeAllClient::channels() const { return impl_->channels; }
uint64_t SubscribeAllClient::messages() const { return impl_->messages; }
uint64_t SubscribeAllClient::bytes() const { return impl_->bytes; }

void SubscribeAllClient::close() {
  Impl& d = *impl_;
  if (!d.thread.joinable()) return;
  boost::asio::post(d.ws.get_io_service(), [&d] {
    websocketpp::lib::error_code ec;
    if (d.open) d.ws.close(d.hdl, websocketpp::close::status::normal, "done", ec);
    d.ws.stop_perpetual();
  });
  // a server that does not answer the close in time is cut
  boost::asio::steady_timer timer(d.ws.get_io_service(), std::chrono::seconds(1));
  timer.async_wait([&d](const boost::system::error_code&) { d.ws.stop(); });
  d.thread.join();
}

}  // namespace cell::foxglove
