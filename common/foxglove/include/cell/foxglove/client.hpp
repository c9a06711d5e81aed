#pragma once
// A client of the Foxglove WebSocket protocol that subscribes to every channel a server
// advertises and counts what it receives: cell-bench attaches it to `cellctl bridge` to
// measure the cell with a viewer watching. Not a viewer: it decodes nothing.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace cell::foxglove {

class SubscribeAllClient {
 public:
  /// Connects to `url` (ws://HOST:PORT) on a thread of its own. @throw ServerError
  explicit SubscribeAllClient(const std::string& url);
  ~SubscribeAllClient();
  SubscribeAllClient(const SubscribeAllClient&) = delete;
  SubscribeAllClient& operator=(const SubscribeAllClient&) = delete;

  bool connected() const;
  /// Channels subscribed to, messages and bytes received so far.
  uint64_t channels() const;
  uint64_t messages() const;
  uint64_t bytes() const;
  /// Closes the connection and joins its thread.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cell::foxglove
