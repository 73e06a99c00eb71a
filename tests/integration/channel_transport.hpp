// SPDX-License-Identifier: MIT
// A Transport over two in-memory byte channels (the tests' own: a faulty one, a plain
// queue), for running a host Session against an endpoint in the same process. A Channel
// has write(bytes, n) and read(out, n, timeout_ms) -> size_t.
#pragma once

#include <string>

#include "headkit/device/transport.hpp"

namespace headkit::device {

template <class Channel>
class ChannelTransport : public Transport {
 public:
  ChannelTransport(Channel& in, Channel& out, std::string name = "memory")
      : in_(in), out_(out), name_(std::move(name)) {}
  size_t read(uint8_t* b, size_t n, int timeout_ms) override { return in_.read(b, n, timeout_ms); }
  void write(const uint8_t* b, size_t n) override { out_.write(b, n); }
  const std::string& name() const override { return name_; }

 private:
  Channel& in_;
  Channel& out_;
  std::string name_;
};

}  // namespace headkit::device
