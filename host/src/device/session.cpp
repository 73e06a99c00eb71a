// SPDX-License-Identifier: MIT
#include "headkit/device/session.hpp"

#include "headkit/device/device_text.hpp"
#include "headkit/protocol/boot_messages.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace headkit::device {

using namespace protocol;

namespace {
// Pending::reason for an answer that named another message than the command's.
constexpr uint8_t kAnsweredAsAnother = 0xFE;

std::string message_name(uint8_t id) {
  std::string name = "an unknown message";
  dispatch_id(id, [&](auto tag) { name = decltype(tag)::Message::kName; });
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", id);
  return name + " (" + hex + ")";
}
}  // namespace

const char* nak_reason_name(NakReason r) {
  switch (r) {
    case NakReason::unknown_message: return "unknown message";
    case NakReason::wrong_length: return "wrong payload length";
    case NakReason::out_of_range: return "a value out of range";
    case NakReason::beyond_limits: return "beyond the joint limits";
    case NakReason::schema_mismatch: return "the host's schema differs from the firmware's";
    case NakReason::not_enabled: return "the axis is not enabled";
    case NakReason::faulted: return "the axis is faulted";
    case NakReason::not_synced: return "no session (handshake first)";
    case NakReason::resend: return "resend";
    case NakReason::version_mismatch: return "the frame was of another protocol version";
    case NakReason::not_at_rest: return "an axis is still moving: enable it once it has come to rest";
    case NakReason::wiring_unconfirmed:
      return "nobody has confirmed the axis's wiring (motor and encoder direction): run `headkit bringup` first";
    case NakReason::not_disabled:
      return "the axis must be disabled and at rest (a bring-up pulse, the wiring; every axis for a config save or "
             "erase, or a restart into the bootloader)";
    case NakReason::not_homed: return "the axis is not homed: its position is unknown until `headkit home`";
    case NakReason::not_holding: return "homing starts from an enabled axis holding at rest (enable it first)";
    case NakReason::unknown_key: return "the firmware has no such configuration key";
    case NakReason::bad_value: return "a value of the wrong type or outside the key's range";
    case NakReason::flash_failed: return "the flash reported an error (the saved configuration is the one before)";
    case NakReason::no_flash: return "this head keeps no configuration in flash (the values last until it resets)";
    case NakReason::no_bootloader: return "this head has no bootloader to update it through (flash it with a probe)";
  }
  return "unknown reason";
}

std::unique_ptr<Session> Session::open(const std::string& port, const SessionOptions& options) {
  return std::make_unique<Session>(open_port(port, options.baud), options, port);
}

Session::Session(std::unique_ptr<Transport> transport, const SessionOptions& options, std::string reopen_name)
    : options_(options), reopen_name_(std::move(reopen_name)) {
  if (reopen_name_.empty()) reopen_name_ = transport->name();
  start(std::move(transport));
  try {
    handshake();
  } catch (...) {
    stop();
    throw;
  }
}

Session::~Session() { stop(); }

int64_t Session::now_us() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - epoch_).count();
}

void Session::start(std::unique_ptr<Transport> transport) {
  transport_ = std::move(transport);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A new first sequence each session, so a late sync from an old one is not this one's.
    // (Processes started back to back see the same now_us(), so the entropy comes from
    // random_device; the nonce tells the firmware this is a new session regardless.)
    std::random_device entropy;
    sender_ = std::make_unique<Sender>(1000, static_cast<uint16_t>(entropy()));
    keepalive_sequence_ = -1;
    session_nonce_ = entropy();
    seen_own_session_ = taken_over_ = false;
    foreign_version_ = -1;
    pending_.clear();
    decoder_ = FrameDecoder();
    identified_ = schema_reported_ = false;
    // A new session may be a restarted head's: nothing of the old clock's mapping (its
    // exchanges, its frames' bound) holds for the new one.
    clock_ = ClockSync();
    set_error("");
    telemetry_loss_ = LossCounter();
    to_deliver_.clear();
    for (auto& bits : reported_fault_bits_) bits = 0;
  }
  lost_ = false;
  running_ = true;
  io_ = std::thread([this] { io_loop(); });
}

void Session::stop() {
  running_ = false;
  if (io_.joinable()) io_.join();
  io_id_ = std::thread::id();  // a joined thread's id may be reused by another
}

void Session::refuse_on_io_thread(const char* what) const {
  if (std::this_thread::get_id() != io_id_.load()) return;
  throw Error(std::string(what) +
              " was called from the telemetry handler, on the session's I/O thread: it would "
              "wait for an answer only that thread can read. Call it from another thread (the handler may call "
              "what does not wait on the head: mcu_time_at(), fault_tally(), send_setpoint(), ...)");
}

void Session::reconnect() {
  refuse_on_io_thread("reconnect()");
  stop();
  start(open_port(reopen_name_, options_.baud));
  handshake();
}

void Session::handshake() {
  IdentifyRequest hello;
  hello.host_schema_hash = options_.host_schema_hash;
  hello.session_nonce = session_nonce_;
  uint8_t payload[kMaxPayloadSize];
  const std::size_t hello_size = encode_payload(hello, payload);
  run_command(IdentifyRequest::kId, IdentifyRequest::kName, payload, hello_size, true);
  // The identity travels in its own frame ahead of the ack; if the link lost it, ask again
  // (within the session now, so without the sync flag).
  for (int attempt = 0; attempt < 20; ++attempt) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (identified_) break;
    }
    run_command(IdentifyRequest::kId, IdentifyRequest::kName, payload, hello_size);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (!identified_) throw DeviceTimeout(transport_->name() + ": the device acknowledged but never identified itself");
  if (identity_.protocol_version != kProtocolVersion) {
    throw ProtocolError(transport_->name() + ": the head speaks protocol version " +
                        std::to_string(identity_.protocol_version) + ", this host version " +
                        std::to_string(kProtocolVersion));
  }
  if (identity_.schema_hash == options_.host_schema_hash) {
    schema_differences_.clear();
    return;
  }
  if (identity_.schema_hash == kBootSchemaHash) {
    // Not the application: nothing but an update is to be had from it.
    schema_differences_ = "the head is in its bootloader (" + device_text(identity_.firmware_build) +
                          "), waiting for a firmware update, not running the application: "
                          "`headkit --port " +
                          transport_->name() + " flash` writes this host's firmware";
    return;
  }
  lock.unlock();
  // Ask which messages differ, to say so (again if the report was lost on the way).
  uint8_t none[1];
  for (int attempt = 0; attempt < 20; ++attempt) {
    run_command(SchemaRequest::kId, SchemaRequest::kName, none, 0);
    std::lock_guard<std::mutex> relock(mutex_);
    if (schema_reported_) break;
  }
  lock.lock();
  std::ostringstream diff;
  diff << "the firmware's schema (" << std::hex << identity_.schema_hash << ") differs from this host's ("
       << options_.host_schema_hash << std::dec << ")";
  if (schema_reported_) {
    const SchemaReport ours = schema_report(AllMessages{});
    std::string differing;
    for (int i = 0; i < ours.count; ++i) {
      bool same = false;
      for (int k = 0; k < firmware_schema_.count; ++k) {
        same |= firmware_schema_.ids[k] == ours.ids[i] && firmware_schema_.hashes[k] == ours.hashes[i];
      }
      if (!same) {
        dispatch_id(ours.ids[i], [&](auto tag) {
          differing += (differing.empty() ? "" : ", ") + std::string(decltype(tag)::Message::kName);
        });
      }
    }
    if (!differing.empty()) diff << "; messages that differ: " << differing;
  }
  diff << ". To run this host's firmware on the head: `headkit --port " << transport_->name() << " flash`";
  schema_differences_ = diff.str();
}

void Session::enable(uint8_t axis_mask) {
  if (!schema_matches())
    throw CommandRefused("refusing to enable motors: " + schema_differences_, NakReason::schema_mismatch);
  Enable e;
  e.axis_mask = axis_mask;
  command(e);
  // Enabling clears the axes' faults: what was reported of them before is history.
  std::lock_guard<std::mutex> lock(mutex_);
  for (int a = 0; a < kAxes; ++a) {
    if (axis_mask & (1u << a)) reported_fault_bits_[a] = 0;
  }
  reported_fault_bits_[kAxes] = 0;
}

uint16_t Session::reported_fault_bits(int axis) const {
  if (axis < 0 || axis > kAxes) throw InvalidArgument("reported_fault_bits: no axis " + std::to_string(axis));
  std::lock_guard<std::mutex> lock(mutex_);
  return reported_fault_bits_[axis];
}

void Session::throw_if_lost() const {
  if (lost_) throw_lost();
}

void Session::throw_lost() const {
  if (taken_over_) throw SessionTakenOver(last_error());
  throw DeviceLost(last_error());
}

void Session::send_frame(uint8_t id, uint16_t sequence, uint8_t flags, const uint8_t* payload, std::size_t size) {
  if (lost_) throw_lost();
  uint8_t wire[kMaxWireSize];
  const std::size_t n = encode_frame({kProtocolVersion, id, sequence, flags, static_cast<uint32_t>(now_us())}, payload,
                                     size, wire, sizeof wire);
  std::lock_guard<std::mutex> lock(write_mutex_);
  transport_->write(wire, n);
}

void Session::run_command(uint8_t id, const char* name, const uint8_t* payload, std::size_t size, bool sync) {
  refuse_on_io_thread(name);
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = Clock::now() + options_.command_timeout;
  if (!changed_.wait_until(lock, deadline, [&] { return lost_ || sender_->can_queue(); })) {
    throw DeviceTimeout(std::string(name) + ": the command window stayed full");
  }
  if (lost_) throw_lost();
  const int32_t seq = sender_->queue(id, payload, size, sync);
  last_queued_us_ = now_us();
  Pending& p = pending_[static_cast<uint16_t>(seq)];
  p = Pending{};
  // Send it now rather than when the I/O thread next wakes.
  if (!service_sender()) throw_lost();
  const bool answered = changed_.wait_until(lock, deadline,
                                            [&] { return lost_ || pending_[static_cast<uint16_t>(seq)].done; });
  const Pending result = pending_[static_cast<uint16_t>(seq)];
  pending_.erase(static_cast<uint16_t>(seq));
  if (!answered) {
    std::string why = std::string(name) + ": no answer from " + transport_->name() + " in " +
                      std::to_string(options_.command_timeout.count()) + " ms";
    if (foreign_version_ >= 0) {
      why += " (it sends frames of protocol version " + std::to_string(foreign_version_) +
             "; this host speaks version " + std::to_string(kProtocolVersion) + ")";
    }
    throw DeviceTimeout(why);
  }
  if (lost_ && !result.done) throw_lost();
  if (result.outcome == Sender::Outcome::nakked && result.reason == kAnsweredAsAnother) {
    throw ProtocolError(std::string(name) + ": the head answered it as " + message_name(result.answered_as) +
                        ": not a head this host can trust to have done what it asked");
  }
  if (result.outcome == Sender::Outcome::nakked) {
    const auto reason = static_cast<NakReason>(result.reason);
    throw CommandRefused(std::string(name) + " refused: " + nak_reason_name(reason) + " (" +
                             protocol::nak_name(static_cast<uint8_t>(reason)) + ")",
                         reason);
  }
  if (result.outcome == Sender::Outcome::gave_up) throw DeviceTimeout(std::string(name) + ": gave up retransmitting");
}

void Session::finish(uint16_t sequence, Sender::Outcome outcome, uint8_t reason) {
  // Nobody waits for a ping: it only frees the keepalive slot. (Recording it as pending
  // once left pending_ never empty again, so no further ping went out and the clock sync
  // starved after the handshake.)
  if (static_cast<int32_t>(sequence) == keepalive_sequence_) {
    keepalive_sequence_ = -1;
    return;
  }
  pending_[sequence] = {true, outcome, reason};
  changed_.notify_all();
}

void Session::mark_taken_over(uint32_t other_nonce) {
  if (other_nonce == 0) {
    // No session at all: the firmware restarted (a reset, a power cycle) and knows none.
    set_error("the head restarted and its session ended; reconnect() starts a new one");
  } else {
    char nonce[16];
    std::snprintf(nonce, sizeof nonce, "%08x", other_nonce);
    set_error("another host (session " + std::string(nonce) + ") took the head over; reconnect() takes it back");
    taken_over_ = true;
  }
  lost_ = true;
  changed_.notify_all();
}

bool Session::answer_is_ours(uint16_t sequence, uint8_t message_id, uint32_t nonce, uint64_t now) {
  if (nonce != session_nonce_) {
    // Before our first answer, a stale reply of an earlier session still on the line;
    // after it, another host's handshake ended ours.
    if (seen_own_session_) mark_taken_over(nonce);
    return false;
  }
  seen_own_session_ = true;
  for (std::size_t i = 0; i < Sender::window(); ++i) {
    const auto& s = sender_->slots()[i];
    if (!s.used || s.sequence != sequence || s.message_id == message_id) continue;
    // The answer to this sequence names another message: the command is answered, wrongly.
    sender_->on_reply(sequence, true, kAnsweredAsAnother, now, [&](uint16_t seq, uint8_t, Sender::Outcome, uint8_t) {
      if (static_cast<int32_t>(seq) == keepalive_sequence_) {
        keepalive_sequence_ = -1;
        return;
      }
      pending_[seq] = {true, Sender::Outcome::nakked, kAnsweredAsAnother, message_id};
      changed_.notify_all();
    });
    return false;
  }
  return true;
}

void Session::mark_lost(const DeviceLost& e) {
  set_error(std::string("device lost: ") + e.what());
  lost_ = true;
  changed_.notify_all();
}

bool Session::service_sender() {
  try {
    sender_->service(
        static_cast<uint64_t>(now_us()),
        [&](const Sender::Slot& s) { send_frame(s.message_id, s.sequence, s.flags, s.payload, s.size); },
        [&](uint16_t seq, uint8_t, Sender::Outcome outcome, uint8_t reason) { finish(seq, outcome, reason); });
    return true;
  } catch (const DeviceLost& e) {
    mark_lost(e);
    return false;
  }
}

void Session::io_loop() {
  io_id_ = std::this_thread::get_id();
  uint8_t buffer[512];
  while (running_) {
    std::size_t n = 0;
    try {
      n = transport_->read(buffer, sizeof buffer, 2);
    } catch (const DeviceLost& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      mark_lost(e);
      return;
    }
    // Decoding under mutex_, then the handler without it (it may call back into the
    // session); delivery_mutex_ across both, so no subscribe_telemetry() swaps the handler
    // between a frame's decoding and its delivery.
    std::lock_guard<std::mutex> delivering(delivery_mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < n; ++i) {
        if (decoder_.push(buffer[i])) on_frame(decoder_.header(), decoder_.payload(), decoder_.payload_size());
        FrameHeader foreign;
        if (decoder_.take_foreign_frame(foreign)) foreign_version_ = foreign.version;
      }
      deliveries_.swap(to_deliver_);
      to_deliver_.clear();
      delivering_ = telemetry_handler_;
      if (lost_) return;  // taken over while reading
      const int64_t now = now_us();
      if (options_.keepalive.count() > 0 && identified_ && keepalive_sequence_ < 0 && pending_.empty() &&
          sender_->can_queue() && now - last_queued_us_ >= options_.keepalive.count() * 1000) {
        keepalive_sequence_ = sender_->queue(Ping::kId, nullptr, 0, false);
        last_queued_us_ = now;
      }
      if (!service_sender()) return;
    }
    deliver_telemetry();
    if (lost_) return;  // the handler threw
  }
}

void Session::deliver_telemetry() {
  if (!delivering_) return;
  try {
    for (const Delivery& d : deliveries_) (*delivering_)(d.telemetry, d.host_time_us);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    mark_lost(DeviceLost(std::string("the telemetry handler threw (") + e.what() + "); the session stopped"));
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    mark_lost(DeviceLost("the telemetry handler threw a non-standard exception; the session stopped"));
  }
  deliveries_.clear();
}

void Session::on_frame(const FrameHeader& h, const uint8_t* payload, std::size_t size) {
  const int64_t now = now_us();
  // Every frame bounds the clock mapping: it cannot have come before it was stamped.
  clock_.arrived(h.time_us, now);
  auto done = [&](uint16_t seq, uint8_t, Sender::Outcome outcome, uint8_t reason) { finish(seq, outcome, reason); };
  switch (h.message_id) {
    case Ack::kId: {
      Ack a;
      if (decode_payload(payload, size, a) != DecodeError::none) return;
      if (!answer_is_ours(a.sequence, a.message_id, a.session_nonce, static_cast<uint64_t>(now))) return;
      // An unambiguous exchange (answered on its first try) is a clock-sync sample.
      for (std::size_t i = 0; i < Sender::window(); ++i) {
        const auto& s = sender_->slots()[i];
        if (s.used && s.sequence == a.sequence && s.tries == 1) {
          clock_.add(static_cast<int64_t>(s.sent_us), h.time_us, now);
          const double rtt_us = static_cast<double>(now - static_cast<int64_t>(s.sent_us));
          if (!(rtt_us >= least_round_trip_us_)) least_round_trip_us_ = rtt_us;
          if (!(rtt_us <= worst_round_trip_us_)) worst_round_trip_us_ = rtt_us;
        }
      }
      sender_->on_reply(a.sequence, false, 0, static_cast<uint64_t>(now), done);
      return;
    }
    case Nak::kId: {
      Nak k;
      if (decode_payload(payload, size, k) != DecodeError::none) return;
      const bool resend = k.reason == static_cast<uint8_t>(NakReason::resend);
      // A resend request names no message (id 0): only its session is checked.
      if (resend && k.session_nonce != session_nonce_) {
        if (seen_own_session_) mark_taken_over(k.session_nonce);
        return;
      }
      if (!resend && !answer_is_ours(k.sequence, k.message_id, k.session_nonce, static_cast<uint64_t>(now))) return;
      if (resend) {
        sender_->on_resend_request(k.sequence, static_cast<uint64_t>(now));
      } else {
        sender_->on_reply(k.sequence, true, k.reason, static_cast<uint64_t>(now), done);
      }
      return;
    }
    case Identify::kId:
      if (decode_payload(payload, size, identity_) == DecodeError::none) identified_ = true;
      return;
    case SchemaReport::kId:
      if (decode_payload(payload, size, firmware_schema_) == DecodeError::none) schema_reported_ = true;
      return;
    case Telemetry::kId: {
      Telemetry t;
      if (decode_payload(payload, size, t) != DecodeError::none) return;
      telemetry_loss_.seen(h.sequence);
      if (telemetry_handler_) {
        const double host_time = clock_.ready() ? clock_.host_time_of_stamp(h.time_us, now) : static_cast<double>(now);
        to_deliver_.push_back({t, host_time});
      }
      return;
    }
    case Stats::kId:
      decode_payload(payload, size, stats_);  // it precedes the ack of its request
      return;
    case ConfigValue::kId:
    case ConfigSaved::kId:
    case ConfigStatus::kId:
    case GeometryReport::kId:
      replies_[h.message_id].assign(payload, payload + size);  // each precedes the ack of its request
      return;
    case AxisModelReport::kId: {
      AxisModelReport m;
      if (decode_payload(payload, size, m) != DecodeError::none) return;
      axis_models_[m.axis] = m;  // valid(): axis < kAxes
      axis_model_reported_[m.axis] = true;
      return;
    }
    case PulseReport::kId: {
      PulseReport r;
      if (decode_payload(payload, size, r) != DecodeError::none) return;
      pulse_reports_[r.axis] = r;  // valid(): axis < kAxes
      ++pulse_reports_seen_[r.axis];
      changed_.notify_all();
      return;
    }
    case HomeReport::kId: {
      HomeReport r;
      if (decode_payload(payload, size, r) != DecodeError::none) return;
      home_reports_[r.axis] = r;  // valid(): axis < kAxes
      ++home_reports_seen_[r.axis];
      changed_.notify_all();
      return;
    }
    case FaultReport::kId: {
      FaultReport r;
      if (decode_payload(payload, size, r) != DecodeError::none) return;
      if (fault_reports_.size() >= 256) fault_reports_.erase(fault_reports_.begin());
      fault_reports_.push_back(r);
      if (r.code < kFaultCodeCount) {
        ++fault_tallies_[r.code].count;
        fault_tallies_[r.code].last_detail = r.detail;
        if (r.axis <= kAxes) reported_fault_bits_[r.axis] |= static_cast<uint16_t>(1u << r.code);
      }
      return;
    }
    default: return;  // debug text: not consumed here yet
  }
}

void Session::subscribe_telemetry(uint16_t rate_hz, TelemetryHandler handler) {
  refuse_on_io_thread("subscribe_telemetry()");  // before delivery_mutex_, which that thread holds
  TelemetryRequest r;
  r.rate_hz = rate_hz;
  auto next = handler ? std::make_shared<const TelemetryHandler>(std::move(handler)) : nullptr;
  const auto swap_in = [&] {
    // Waits out a delivery in progress: the old handler is not running once this returns.
    std::lock_guard<std::mutex> delivering(delivery_mutex_);
    std::lock_guard<std::mutex> lock(mutex_);
    telemetry_handler_ = std::move(next);
  };
  if (rate_hz == 0) {
    // Stop first, then let go of the handler: every frame sent before the firmware
    // stopped arrives before its ack, so each still reaches the handler it was sent for.
    command(r);
    swap_in();
    return;
  }
  swap_in();
  command(r);
}

Stats Session::request_stats() {
  command(StatsRequest{});
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

template <class R, class C>
R Session::request_reply(const C& c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replies_.erase(R::kId);
  }
  command(c);
  std::lock_guard<std::mutex> lock(mutex_);
  R r;
  const auto it = replies_.find(R::kId);
  if (it == replies_.end() || decode_payload(it->second.data(), it->second.size(), r) != DecodeError::none) {
    throw ProtocolError(std::string("the head acknowledged ") + C::kName + " but sent no valid " + R::kName);
  }
  return r;
}

ConfigValue Session::request_config_value(uint16_t key) {
  ConfigGet g;
  g.key = key;
  const ConfigValue v = request_reply<ConfigValue>(g);
  if (v.key != key) {
    throw ProtocolError("the head answered config_get of key " + std::to_string(key) + " with key " +
                        std::to_string(v.key));
  }
  return v;
}

ConfigSaved Session::save_config() { return request_reply<ConfigSaved>(ConfigSave{}); }

ConfigStatus Session::request_config_status() { return request_reply<ConfigStatus>(ConfigStatusRequest{}); }

GeometryReport Session::request_geometry() { return request_reply<GeometryReport>(GeometryRequest{}); }

double Session::take_round_trip_excess_ms() {
  std::lock_guard<std::mutex> lock(mutex_);
  double worst_us = worst_round_trip_us_;
  // An exchange still waiting for its answer has taken at least its age so far. Behind a
  // backlog of setpoints no keepalive comes back until the backlog has drained: counting
  // only the answered ones, a stream would hear nothing while it fell furthest behind.
  const double now = static_cast<double>(now_us());
  for (std::size_t i = 0; i < Sender::window(); ++i) {
    const auto& slot = sender_->slots()[i];
    if (!slot.used || slot.tries == 0) continue;
    const double age_us = now - static_cast<double>(slot.first_sent_us);
    if (!(age_us <= worst_us)) worst_us = age_us;  // also when none was answered (NaN)
  }
  const double excess_ms = (worst_us - least_round_trip_us_) / 1000.0;
  worst_round_trip_us_ = NAN;
  return excess_ms;
}

AxisModelReport Session::request_axis_model(int axis) {
  if (axis < 0 || axis >= kAxes) {
    throw InvalidArgument("axis_model: axis " + std::to_string(axis) + " is not 0 (alt), 1 (az_left) or 2 (az_right)");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    axis_model_reported_[axis] = false;
  }
  AxisModelRequest r;
  r.axis = static_cast<uint8_t>(axis);
  command(r);  // the report precedes the ack
  std::lock_guard<std::mutex> lock(mutex_);
  if (!axis_model_reported_[axis]) {
    throw ProtocolError("the head acknowledged axis_model_request for axis " + std::to_string(axis) +
                        " but sent no valid axis_model_report (every value finite, the positive ones positive)");
  }
  return axis_models_[axis];
}

PulseReport Session::open_loop_pulse(const OpenLoopPulse& pulse, std::chrono::milliseconds timeout) {
  uint32_t seen_before = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_before = pulse_reports_seen_[pulse.axis];
  }
  command(pulse);  // throws CommandRefused with the firmware's reason
  std::unique_lock<std::mutex> lock(mutex_);
  const bool reported = changed_.wait_for(lock, timeout,
                                          [&] { return pulse_reports_seen_[pulse.axis] != seen_before || lost_; });
  if (lost_) {
    lock.unlock();
    throw_if_lost();
  }
  if (!reported) {
    throw DeviceTimeout("the head took the open-loop pulse on axis " + std::string(kAxisNames[pulse.axis]) +
                        " but sent no pulse_report within " + std::to_string(timeout.count()) + " ms");
  }
  return pulse_reports_[pulse.axis];
}

std::vector<HomeReport> Session::home(uint8_t axis_mask, std::chrono::milliseconds timeout) {
  uint32_t seen_before[kAxes] = {};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int a = 0; a < kAxes; ++a) seen_before[a] = home_reports_seen_[a];
  }
  Home h;
  h.axis_mask = axis_mask;
  command(h);  // throws CommandRefused with the firmware's reason
  auto all_reported = [&] {
    for (int a = 0; a < kAxes; ++a) {
      if ((axis_mask & (1u << a)) && home_reports_seen_[a] == seen_before[a]) return false;
    }
    return true;
  };
  std::unique_lock<std::mutex> lock(mutex_);
  const bool reported = changed_.wait_for(lock, timeout, [&] { return all_reported() || lost_; });
  if (lost_) {
    lock.unlock();
    throw_if_lost();
  }
  std::vector<HomeReport> out;
  for (int a = 0; a < kAxes; ++a) {
    if (!(axis_mask & (1u << a))) continue;
    if (!reported && home_reports_seen_[a] == seen_before[a]) {
      throw DeviceTimeout("the head took the home command but axis " + std::string(kAxisNames[a]) +
                          " sent no home_report within " + std::to_string(timeout.count()) + " ms");
    }
    out.push_back(home_reports_[a]);
  }
  return out;
}

std::vector<FaultReport> Session::take_fault_reports() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<FaultReport> out;
  out.swap(fault_reports_);
  return out;
}

Session::FaultTally Session::fault_tally(FaultCode code) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto c = static_cast<uint8_t>(code);
  return c < kFaultCodeCount ? fault_tallies_[c] : FaultTally{};
}

uint32_t Session::telemetry_received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return telemetry_loss_.received();
}
uint32_t Session::telemetry_lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return telemetry_loss_.lost();
}
ClockSync Session::clock() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clock_;
}
double Session::mcu_time_at(double host_us) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clock_.mcu_at(host_us);
}
void Session::set_error(const std::string& text) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  error_ = text;
}
std::string Session::last_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return error_;
}
uint32_t Session::retransmissions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sender_->retransmissions();
}

}  // namespace headkit::device
