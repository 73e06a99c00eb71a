// SPDX-License-Identifier: MIT
// The persistent configuration on the simulated head, over the protocol: the defaults
// with nothing saved; a saved configuration is what the next boot runs on (the loop rate
// only then); ConfigSet goes through the checks of the Set* commands; values in flash
// that are out of range or refused are counted and not applied; a format-1 record boots
// migrated; saving and erasing only with every axis disabled and at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "headkit/firmware/config_store.hpp"
#include "headkit/protocol/crc32c.hpp"
#include "headkit/sim/nor_flash.hpp"
#include "seeded_rng.hpp"
#include "sim_driver.hpp"

namespace headkit::servo_test {
namespace {

using firmware::ConfigStore;
using protocol::axis_key;
using protocol::AxisField;
using protocol::config_bits;
using protocol::config_real;
using protocol::HeadKey;

constexpr uint32_t kSector_bytes = 16 * 1024;
constexpr uint16_t head_key(HeadKey k) { return static_cast<uint16_t>(k); }

struct Head {
  sim::NorFlash flash{kSector_bytes};
  SimDriver d{firmware::with_absolute_encoders(firmware::default_head_config("sim")), &flash};
  Head() { d.handshake(); }

  bool set(uint16_t key, uint32_t value) {
    ConfigSet m;
    m.key = key;
    m.value = value;
    return d.command(m);
  }
  bool set(uint16_t key, float value) { return set(key, config_bits(value)); }
  uint32_t get(uint16_t key) {
    ConfigGet m;
    m.key = key;
    EXPECT_TRUE(d.command(m)) << "config_get " << key;
    return d.config_values.empty() ? 0 : d.config_values.back().value;
  }
  float get_real(uint16_t key) { return config_real(get(key)); }
  ConfigStatus status() {
    EXPECT_TRUE(d.command(ConfigStatusRequest{}));
    return d.config_statuses.empty() ? ConfigStatus{} : d.config_statuses.back();
  }
  bool save() { return d.command(ConfigSave{}); }
  NakReason last_nak() const { return static_cast<NakReason>(d.last_nak.reason); }
  void reboot() {
    d.head.restart();
    d.handshake(kSchemaHash, ++nonce_);
  }

 private:
  uint32_t nonce_ = 1;
};

TEST(ConfigOnTheHead, WithNothingSavedTheHeadBootsOnTheBoardsDefaults) {
  Head h;
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.origin, static_cast<uint8_t>(ConfigOrigin::defaults));
  EXPECT_EQ(st.has_flash, 1);
  EXPECT_EQ(st.sector_size_bytes, kSector_bytes);
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  EXPECT_EQ(h.get_real(axis_key(0, AxisField::position_kp_per_s)), board.axes[0].gains.position_kp_per_s);
  EXPECT_EQ(h.get_real(axis_key(2, AxisField::soft_max_rad)), board.axes[2].soft.max_rad);
  EXPECT_EQ(h.get(head_key(HeadKey::loop_rate_hz)), board.loop_rate_hz);
  EXPECT_NEAR(h.get_real(head_key(HeadKey::camera_focal_px)), 980.5, 1e-3);
  EXPECT_NEAR(h.get_real(head_key(HeadKey::camera_measured_px_per_deg_x)), 17.75, 1e-5);
  EXPECT_NEAR(h.get_real(head_key(HeadKey::geometry_right_offset_mm)), 152.4, 1e-4);
  EXPECT_FALSE(h.set(0x7777, 1.0f));
  EXPECT_EQ(h.last_nak(), NakReason::unknown_key);
  EXPECT_EQ(h.d.last_nak.detail, 0x7777);
}

TEST(ConfigOnTheHead, ASavedConfigurationIsWhatTheNextBootRunsOn) {
  Head h;
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  const uint16_t kp = axis_key(1, AxisField::position_kp_per_s), soft_min = axis_key(0, AxisField::soft_min_rad),
                 speed = axis_key(2, AxisField::max_velocity_rad_s),
                 offset = axis_key(0, AxisField::homing_home_offset_rad), motor = axis_key(2, AxisField::motor_sign),
                 focal = head_key(HeadKey::camera_focal_px), rate = head_key(HeadKey::loop_rate_hz);
  const float new_kp = 0.8f * board.axes[1].gains.position_kp_per_s;
  ASSERT_TRUE(h.set(kp, new_kp));
  ASSERT_TRUE(h.set(soft_min, -0.5f));
  ASSERT_TRUE(h.set(speed, 0.5f * board.axes[2].motion.max_velocity));
  ASSERT_TRUE(h.set(offset, 0.25f));
  ASSERT_TRUE(h.set(motor, config_bits(int32_t{-1})));
  ASSERT_TRUE(h.set(focal, 1000.25f));
  ASSERT_TRUE(h.set(rate, config_bits(int32_t{8000})));
  // Live at once, but the loop rate: for the next boot.
  EXPECT_EQ(h.d.head.core().axis_config(1).gains.position_kp_per_s, new_kp);
  EXPECT_EQ(h.d.head.core().config().axes[2].motor_direction, -1);
  EXPECT_EQ(h.d.head.core().config().loop_rate_hz, 10000u);
  EXPECT_EQ(h.get(rate), 8000u);
  EXPECT_EQ(h.status().unsaved_changes, 1);

  ASSERT_TRUE(h.save());
  ASSERT_EQ(h.d.config_saves.size(), 1u);
  EXPECT_EQ(h.d.config_saves[0].sequence, 1u);
  EXPECT_EQ(h.d.config_saves[0].bytes_written, ConfigStore::record_bytes());
  EXPECT_EQ(h.d.config_saves[0].words_programmed, ConfigStore::record_bytes() / 4);
  EXPECT_EQ(h.status().unsaved_changes, 0);

  h.reboot();
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.origin, static_cast<uint8_t>(ConfigOrigin::record));
  EXPECT_EQ(st.sequence, 1u);
  EXPECT_EQ(st.keys_applied, protocol::kConfigKeyCount);
  EXPECT_EQ(st.keys_refused, 0);
  EXPECT_EQ(st.keys_defaulted, 0);
  EXPECT_EQ(h.get_real(kp), new_kp);
  EXPECT_EQ(h.get_real(soft_min), -0.5f);
  EXPECT_EQ(h.d.head.core().axis_config(0).soft.min_rad, -0.5f);
  EXPECT_EQ(h.get_real(speed), 0.5f * board.axes[2].motion.max_velocity);
  EXPECT_EQ(h.get_real(offset), 0.25f);
  EXPECT_EQ(h.d.head.core().config().axes[0].homing.home_offset_rad, 0.25f);
  EXPECT_EQ(h.d.head.core().config().axes[2].motor_direction, -1);
  EXPECT_EQ(h.get_real(focal), 1000.25f);
  EXPECT_EQ(h.d.head.core().config().loop_rate_hz, 8000u);  // now
  EXPECT_NEAR(h.d.head.core().period_s(), 1.0 / 8000, 1e-9);
  // The board's ceilings stay the board's: a soft limit may widen back to them.
  EXPECT_TRUE(h.set(soft_min, board.axes[0].soft.min_rad));

  // Erased: the next boot is the board's again.
  ASSERT_TRUE(h.d.command(ConfigErase{}));
  h.reboot();
  EXPECT_EQ(h.status().origin, static_cast<uint8_t>(ConfigOrigin::defaults));
  EXPECT_EQ(h.get_real(kp), board.axes[1].gains.position_kp_per_s);
  EXPECT_EQ(h.d.head.core().config().loop_rate_hz, 10000u);
}

TEST(ConfigOnTheHead, ConfigSetTakesOnlyWhatTheSetCommandsWould) {
  Head h;
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  // The key's own range and type.
  EXPECT_FALSE(h.set(axis_key(0, AxisField::position_kp_per_s), std::nanf("")));
  EXPECT_EQ(h.last_nak(), NakReason::bad_value);
  EXPECT_FALSE(h.set(axis_key(0, AxisField::wiring_confirmed), uint32_t{2}));
  EXPECT_EQ(h.last_nak(), NakReason::bad_value);
  EXPECT_FALSE(h.set(axis_key(0, AxisField::motor_sign), config_bits(int32_t{0})));  // SetWiring's: +1 or -1
  EXPECT_EQ(h.last_nak(), NakReason::bad_value);
  // SetGains': a velocity loop 20 times the shipped bandwidth, beyond what the observer and
  // the loop rate allow (gain_bounds.hpp).
  EXPECT_FALSE(h.set(axis_key(1, AxisField::velocity_kp_Nms), 20.0f * board.axes[1].gains.velocity_kp_Nms));
  EXPECT_EQ(h.last_nak(), NakReason::out_of_range);
  // SetLimits': no wider than the board's.
  EXPECT_FALSE(h.set(axis_key(2, AxisField::soft_max_rad), board.axes[2].soft.max_rad + 0.1f));
  EXPECT_EQ(h.last_nak(), NakReason::beyond_limits);
  EXPECT_FALSE(h.set(axis_key(2, AxisField::soft_min_rad), board.axes[2].soft.max_rad));  // min < max
  EXPECT_EQ(h.last_nak(), NakReason::out_of_range);
  // SetTrajectory's: no faster than the board's, nor slower than 1 % of it.
  EXPECT_FALSE(h.set(axis_key(0, AxisField::max_acceleration_rad_s2), 2.0f * board.axes[0].motion.max_acceleration));
  EXPECT_EQ(h.last_nak(), NakReason::beyond_limits);
  EXPECT_FALSE(h.set(axis_key(0, AxisField::max_velocity_rad_s), 0.001f * board.axes[0].motion.max_velocity));
  EXPECT_EQ(h.last_nak(), NakReason::out_of_range);
  // SetWiring's: only on a disabled axis; and a save only with all of them disabled.
  ASSERT_TRUE(h.d.enable_all());
  h.d.run_ms(20);
  EXPECT_FALSE(h.set(axis_key(1, AxisField::encoder_sign), config_bits(int32_t{-1})));
  EXPECT_EQ(h.last_nak(), NakReason::not_disabled);
  EXPECT_FALSE(h.save());
  EXPECT_EQ(h.last_nak(), NakReason::not_disabled);
  EXPECT_FALSE(h.d.command(ConfigErase{}));
  EXPECT_EQ(h.last_nak(), NakReason::not_disabled);
  // Nothing refused was taken.
  EXPECT_EQ(h.d.head.core().axis_config(2).soft.max_rad, board.axes[2].soft.max_rad);
  EXPECT_EQ(h.d.head.core().config().axes[1].encoder.direction, 1);
  EXPECT_EQ(h.flash.words_programmed(), 0u);
}

// A record written by hand, as a corrupted or hostile flash could hold one: a valid CRC
// over values the controller must not take.
void write_record(sim::NorFlash& flash, const std::vector<std::pair<uint16_t, uint32_t>>& entries, uint16_t version,
                  uint32_t sequence, std::vector<uint32_t> payload = {}) {
  for (const auto& [key, value] : entries) {
    payload.push_back(key);
    payload.push_back(value);
  }
  std::vector<uint32_t> w = {ConfigStore::kMagic, version | (static_cast<uint32_t>(payload.size() * 4) << 16),
                             sequence};
  w.insert(w.end(), payload.begin(), payload.end());
  std::vector<uint8_t> bytes(w.size() * 4);
  std::memcpy(bytes.data(), w.data(), bytes.size());
  w.push_back(protocol::crc32c(bytes.data(), bytes.size()));
  for (size_t i = 0; i < w.size(); ++i) ASSERT_TRUE(flash.program_word(0, static_cast<uint32_t>(4 * i), w[i]));
}

TEST(ConfigOnTheHead, ValuesInFlashOutsideTheirRangeOrRefusedByTheChecksAreCountedAndNotApplied) {
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  Head h;
  write_record(h.flash,
               {{axis_key(0, AxisField::position_kp_per_s), config_bits(std::nanf(""))},                 // not a number
                {axis_key(1, AxisField::soft_max_rad), config_bits(board.axes[1].soft.max_rad + 0.2f)},  // wider
                {axis_key(2, AxisField::velocity_kp_Nms), config_bits(1000.0f)},                         // unstable
                {axis_key(2, AxisField::homing_method), config_bits(int32_t{9})},  // no such method
                {axis_key(0, AxisField::soft_min_rad), config_bits(-0.3f)},        // good
                {0x7F01, 5}},                                                      // a newer key
               ConfigStore::kFormatVersion, 3);
  h.reboot();
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.origin, static_cast<uint8_t>(ConfigOrigin::record));
  EXPECT_EQ(st.keys_applied, 1);
  EXPECT_EQ(st.keys_refused, 4);
  EXPECT_EQ(st.keys_unknown, 1);
  EXPECT_EQ(st.keys_defaulted, protocol::kConfigKeyCount - 5);
  const firmware::HeadController& c = h.d.head.core();
  EXPECT_EQ(c.axis_config(0).gains.position_kp_per_s, board.axes[0].gains.position_kp_per_s);
  EXPECT_EQ(c.axis_config(1).soft.max_rad, board.axes[1].soft.max_rad);
  EXPECT_EQ(c.axis_config(2).gains.velocity_kp_Nms, board.axes[2].gains.velocity_kp_Nms);
  EXPECT_EQ(c.config().axes[2].homing.method, board.axes[2].homing.method);
  EXPECT_EQ(c.axis_config(0).soft.min_rad, -0.3f);
  // And the head still moves as the board's.
  ASSERT_TRUE(h.d.enable_all());
  h.d.saccade(5, -5, 5);
  h.d.run_ms(200);
  EXPECT_NEAR(deg_of_rad(c.position_rad(1)), -5, 0.05);
  EXPECT_EQ(c.faults(), 0);
}

// What `tune --apply --save` saves: gains for another bandwidth, a lower velocity gain
// with the integral gain that goes with it. Checked key by key against the defaults of its
// fellows, the velocity gain alone was refused at boot and the integral gain taken: a mix
// no one saved (the CLI's CliConfig.TuneApplySave... found it).
TEST(ConfigOnTheHead, GainsConsistentOnlyAsASetAreLoadedAsTheSetNeverAsAMix) {
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  for (float bandwidth_rad_s : {200.0f, 400.0f, 600.0f, 800.0f}) {
    Head h;
    const int axis = 1;
    const drive::AxisGains g = drive::tune_for(board.axes[axis].model, bandwidth_rad_s);
    write_record(h.flash,
                 {{axis_key(axis, AxisField::position_kp_per_s), config_bits(g.position_kp_per_s)},
                  {axis_key(axis, AxisField::velocity_kp_Nms), config_bits(g.velocity_kp_Nms)},
                  {axis_key(axis, AxisField::velocity_ki_Nm_per_rad), config_bits(g.velocity_ki_Nm_per_rad)},
                  {axis_key(axis, AxisField::acceleration_ff), config_bits(g.acceleration_ff)},
                  {axis_key(axis, AxisField::integrator_limit_Nm), config_bits(g.integrator_limit_Nm)}},
                 ConfigStore::kFormatVersion, 2);
    h.reboot();
    const ConfigStatus st = h.status();
    EXPECT_EQ(st.keys_applied, 5) << bandwidth_rad_s << " rad/s";
    EXPECT_EQ(st.keys_refused, 0) << bandwidth_rad_s << " rad/s";
    const drive::AxisGains& running = h.d.head.core().axis_config(axis).gains;
    EXPECT_EQ(running.velocity_kp_Nms, g.velocity_kp_Nms);
    EXPECT_EQ(running.velocity_ki_Nm_per_rad, g.velocity_ki_Nm_per_rad);
    EXPECT_EQ(running.integrator_limit_Nm, g.integrator_limit_Nm);
  }
}

// A kind with a key out of range is refused whole: a confirmed wiring beside an encoder
// sign that is no sign must not confirm the motor sign saved with it against the default.
TEST(ConfigOnTheHead, AKindWithAKeyOutOfRangeKeepsTheDefaultsOfAllItsKeys) {
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  Head h;
  write_record(h.flash,
               {{axis_key(1, AxisField::motor_sign), config_bits(int32_t{-board.axes[1].motor_direction})},
                {axis_key(1, AxisField::encoder_sign), config_bits(int32_t{7})},  // no sign
                {axis_key(1, AxisField::wiring_confirmed), 1u},
                {axis_key(1, AxisField::soft_min_rad), config_bits(-0.3f)}},  // another kind: taken
               ConfigStore::kFormatVersion, 2);
  h.reboot();
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.keys_applied, 1);
  EXPECT_EQ(st.keys_refused, 3);
  const firmware::HeadController& c = h.d.head.core();
  EXPECT_EQ(c.config().axes[1].motor_direction, board.axes[1].motor_direction);
  EXPECT_EQ(c.config().axes[1].encoder.direction, board.axes[1].encoder.direction);
  EXPECT_EQ(c.axis_config(1).soft.min_rad, -0.3f);
}

// A set whose whole the checks refuse is refused whole: the defaults of all its keys stay.
TEST(ConfigOnTheHead, AGainSetRefusedAsAWholeLeavesEveryGainOfThatAxisAtItsDefault) {
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  Head h;
  const drive::AxisGains tuned = drive::tune_for(board.axes[2].model, 600.0f);
  write_record(h.flash,
               {{axis_key(2, AxisField::velocity_kp_Nms), config_bits(1000.0f)},  // unstable with anything
                {axis_key(2, AxisField::velocity_ki_Nm_per_rad), config_bits(tuned.velocity_ki_Nm_per_rad)},
                {axis_key(0, AxisField::soft_min_rad), config_bits(-0.3f)}},
               ConfigStore::kFormatVersion, 2);
  h.reboot();
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.keys_applied, 1);
  EXPECT_EQ(st.keys_refused, 2);
  const drive::AxisGains& running = h.d.head.core().axis_config(2).gains;
  EXPECT_EQ(running.velocity_kp_Nms, board.axes[2].gains.velocity_kp_Nms);
  EXPECT_EQ(running.velocity_ki_Nm_per_rad, board.axes[2].gains.velocity_ki_Nm_per_rad);
}

TEST(ConfigOnTheHead, AFormat1RecordBootsMigratedAndTheRestTakeTheDefaults) {
  const firmware::HeadConfig board = firmware::with_absolute_encoders(firmware::default_head_config("sim"));
  Head h;
  std::vector<uint32_t> payload;
  for (int a = 0; a < 3; ++a) {
    const drive::AxisGains& g = board.axes[a].gains;
    for (float v : {0.9f * g.position_kp_per_s, g.velocity_kp_Nms, g.velocity_ki_Nm_per_rad, g.acceleration_ff,
                    g.integrator_limit_Nm}) {
      payload.push_back(config_bits(v));
    }
    payload.push_back(static_cast<uint16_t>(int16_t{-300}) | (uint32_t{300} << 16));  // +-30.0 deg
    payload.push_back(config_bits(static_cast<float>(0.5 * board.axes[a].motion.max_velocity * 180.0 / M_PI)));
  }
  write_record(h.flash, {}, ConfigStore::kFormat1, 9, payload);
  h.reboot();
  const ConfigStatus st = h.status();
  EXPECT_EQ(st.origin, static_cast<uint8_t>(ConfigOrigin::migrated));
  EXPECT_EQ(st.record_version, 1);
  EXPECT_EQ(st.keys_applied, 3 * 8);
  EXPECT_EQ(st.keys_refused, 0);
  EXPECT_EQ(st.keys_defaulted, protocol::kConfigKeyCount - size_t{3} * 8);
  const firmware::HeadController& c = h.d.head.core();
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(c.axis_config(a).gains.position_kp_per_s, 0.9f * board.axes[a].gains.position_kp_per_s);
    EXPECT_NEAR(c.axis_config(a).soft.min_rad, -30.0 * M_PI / 180.0, 1e-6);
    EXPECT_NEAR(c.axis_config(a).motion.max_velocity, 0.5 * board.axes[a].motion.max_velocity, 1e-3);
    EXPECT_EQ(c.config().axes[a].wiring_confirmed, board.axes[a].wiring_confirmed);  // a default
  }
  // Saved again, it is of the current format, sequence 10.
  ASSERT_TRUE(h.save());
  EXPECT_EQ(h.d.config_saves.back().sequence, 10u);
  h.reboot();
  EXPECT_EQ(h.status().origin, static_cast<uint8_t>(ConfigOrigin::record));
  EXPECT_NEAR(h.d.head.core().axis_config(2).soft.max_rad, 30.0 * M_PI / 180.0, 1e-6);
}

TEST(ConfigOnTheHead, AHeadWithoutFlashSaysSoAndKeepsItsValuesUntilReset) {
  SimDriver d;
  d.handshake();
  ConfigSet m;
  m.key = axis_key(0, AxisField::soft_max_rad);
  m.value = config_bits(0.5f);
  EXPECT_TRUE(d.command(m));
  EXPECT_FALSE(d.command(ConfigSave{}));
  EXPECT_EQ(d.last_nak.reason, static_cast<uint8_t>(NakReason::no_flash));
  EXPECT_TRUE(d.command(ConfigStatusRequest{}));
  ASSERT_FALSE(d.config_statuses.empty());
  EXPECT_EQ(d.config_statuses.back().has_flash, 0);
}

TEST(ConfigOnTheHead, AHostOfAnotherSchemaCanNeitherReadNorSetNorSave) {
  Head h;
  h.d.handshake(kSchemaHash ^ 1u, 50);
  ConfigGet g;
  EXPECT_FALSE(h.d.command(g));
  EXPECT_EQ(h.last_nak(), NakReason::schema_mismatch);
  EXPECT_FALSE(h.set(axis_key(0, AxisField::soft_max_rad), 0.5f));
  EXPECT_EQ(h.last_nak(), NakReason::schema_mismatch);
  EXPECT_FALSE(h.save());
  EXPECT_EQ(h.last_nak(), NakReason::schema_mismatch);
}

}  // namespace
}  // namespace headkit::servo_test
