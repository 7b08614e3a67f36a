// A device played from a script on a loopback port, for the protocol clients' tests: every
// message the client sends, as the protocol's splitter cuts the byte stream, goes to `answer`
// with its index, and `answer` replies through the connection; the messages are kept.
#pragma once

#include "loopback_server.hpp"

#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace saccade::device {

// `Splitter` has feed(data, size) and next() → optional item; `to_message(item)` gives the
// Message kept and passed to `answer` (a telegram's body, a packet's bytes).
template <class Splitter, class Message>
class ScriptedDevice {
 public:
  using Answer = std::function<void(Connection&, const Message&, int)>;

  template <class ToMessage>
  ScriptedDevice(Answer answer, ToMessage to_message) {
    thread_ = std::thread([this, answer, to_message] {
      server.run([this, answer, to_message](Connection& c) {
        Splitter splitter;
        uint8_t buffer[512];
        for (;;) {
          splitter.feed(buffer, c.read_some(buffer, sizeof buffer, std::chrono::milliseconds(100)));
          while (auto item = splitter.next()) {
            Message message = to_message(*item);
            int k;
            {
              std::lock_guard lock(mutex_);
              k = int(received_.size());
              received_.push_back(message);
            }
            answer(c, message, k);
          }
        }
      });
    });
  }
  ~ScriptedDevice() {
    server.stop();
    thread_.join();
  }
  ScriptedDevice(const ScriptedDevice&) = delete;
  ScriptedDevice& operator=(const ScriptedDevice&) = delete;

  // What the client sent so far, in order.
  std::vector<Message> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

  Faults faults{FaultSettings{}};
  LoopbackServer server{"tcp://127.0.0.1:0", faults};

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::vector<Message> received_;
};

}  // namespace saccade::device
