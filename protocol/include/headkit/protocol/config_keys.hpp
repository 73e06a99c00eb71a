// SPDX-License-Identifier: MIT
// The persistent configuration's keys, named once for the firmware and the host (docs/
// servo.md, "Persistent configuration"): each key's id (uint16 on the wire and in flash,
// never reused), its name, its type, its unit, its range and when it takes effect. The
// table is folded into the schema hash (messages.hpp), so a renamed, renumbered or
// re-ranged key is a different schema.
//
// Names carry their SI unit (`alt.soft_min_rad`): radians inside the library, on the
// wire and in flash. The CLI shows and takes degrees for the keys whose unit is an angle
// (rad, rad/s, rad/s^2), and says so. Per-axis keys are `<axis>.<field>` for alt,
// az_left and az_right, with id (axis + 1) << 8 | the field's number.
//
// A value travels as 32 bits: a float's IEEE 754 bits, an integer's two's complement, a
// bool as 0 or 1. Freestanding, constexpr.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/protocol/crc32c.hpp"
#include "headkit/protocol/head_state.hpp"
#include "headkit/protocol/wire.hpp"

namespace headkit::protocol {

enum class ConfigType : uint8_t { real = 0, integer = 1, boolean = 2 };
enum class ConfigApply : uint8_t {
  live = 0,       // the controller uses a set value at once
  next_boot = 1,  // taken at the next boot (from the saved record): the loop rate
};

inline constexpr float kConfigPi = 3.14159265358979f;

// The keys of the head as a whole: X(enumerator, id, group, field, type, unit, min, max, apply).
// The group is the name's prefix before the dot ("" for none).
#define HEADKIT_CONFIG_HEAD_KEYS(X)                                                                               \
  X(loop_rate_hz, 0x0001, "", "loop_rate_hz", integer, "Hz", 1000.0f, 20000.0f, next_boot)                        \
  X(geometry_neck_offset_mm, 0x0010, "geometry", "neck_offset_mm", real, "mm", -1000.0f, 1000.0f, live)           \
  X(geometry_left_offset_mm, 0x0011, "geometry", "left_offset_mm", real, "mm", -1000.0f, 1000.0f, live)           \
  X(geometry_right_offset_mm, 0x0012, "geometry", "right_offset_mm", real, "mm", -1000.0f, 1000.0f, live)         \
  X(geometry_alt_offset_mm, 0x0013, "geometry", "alt_offset_mm", real, "mm", -1000.0f, 1000.0f, live)             \
  X(geometry_az_offset_mm, 0x0014, "geometry", "az_offset_mm", real, "mm", -1000.0f, 1000.0f, live)               \
  X(geometry_max_alt_rad, 0x0015, "geometry", "max_alt_rad", real, "rad", 0.0f, kConfigPi, live)                  \
  X(geometry_max_az_rad, 0x0016, "geometry", "max_az_rad", real, "rad", 0.0f, kConfigPi, live)                    \
  X(camera_focal_px, 0x0020, "camera", "focal_px", real, "px", 1.0f, 30000.0f, live)                              \
  X(camera_aspect, 0x0021, "camera", "aspect", real, "", 0.1f, 1.9f, live)                                        \
  X(camera_centre_x_px, 0x0022, "camera", "centre_x_px", real, "px", 0.0f, 30000.0f, live)                        \
  X(camera_centre_y_px, 0x0023, "camera", "centre_y_px", real, "px", 0.0f, 30000.0f, live)                        \
  X(camera_measured_px_per_deg_x, 0x0024, "camera", "measured_px_per_deg_x", real, "px/deg", 1.0f, 1000.0f, live) \
  X(camera_measured_px_per_deg_y, 0x0025, "camera", "measured_px_per_deg_y", real, "px/deg", 1.0f, 1000.0f, live)

// Each axis's keys: X(field, number, type, unit, min, max, apply). The ranges are what
// the wire takes; the controller then checks each value as it checks the message that
// sets it (SetGains, SetLimits, SetTrajectory, SetWiring: gains against the drive model,
// limits within the board's, the wiring on a disabled axis).
#define HEADKIT_CONFIG_AXIS_FIELDS(X)                                        \
  X(position_kp_per_s, 0x01, real, "1/s", 0.0f, 100000.0f, live)             \
  X(velocity_kp_Nms, 0x02, real, "N m s/rad", 0.0f, 1000.0f, live)           \
  X(velocity_ki_Nm_per_rad, 0x03, real, "N m/rad", 0.0f, 1000000.0f, live)   \
  X(acceleration_ff, 0x04, real, "", 0.0f, 10.0f, live)                      \
  X(integrator_limit_Nm, 0x05, real, "N m", 0.0f, 1000.0f, live)             \
  X(soft_min_rad, 0x10, real, "rad", -kConfigPi, kConfigPi, live)            \
  X(soft_max_rad, 0x11, real, "rad", -kConfigPi, kConfigPi, live)            \
  X(max_velocity_rad_s, 0x20, real, "rad/s", 0.0f, 10000.0f, live)           \
  X(max_acceleration_rad_s2, 0x21, real, "rad/s^2", 0.0f, 10000000.0f, live) \
  X(motor_sign, 0x30, integer, "", -1.0f, 1.0f, live)                        \
  X(encoder_sign, 0x31, integer, "", -1.0f, 1.0f, live)                      \
  X(wiring_confirmed, 0x32, boolean, "", 0.0f, 1.0f, live)                   \
  X(homing_method, 0x40, integer, "", 0.0f, 3.0f, live)                      \
  X(homing_seek_speed_rad_s, 0x41, real, "rad/s", 0.0f, 100.0f, live)        \
  X(homing_seek_current_A, 0x42, real, "A", 0.0f, 100.0f, live)              \
  X(homing_backoff_rad, 0x43, real, "rad", 0.0f, kConfigPi, live)            \
  X(homing_home_offset_rad, 0x44, real, "rad", -kConfigPi, kConfigPi, live)  \
  X(homing_timeout_ms, 0x45, integer, "ms", 0.0f, 600000.0f, live)

#define HEADKIT_CONFIG_HEAD_KEY_ENUM(NAME, ID, GROUP, FIELD, TYPE, UNIT, MIN, MAX, APPLY) NAME = (ID),
#define HEADKIT_CONFIG_AXIS_FIELD_ENUM(NAME, NUMBER, TYPE, UNIT, MIN, MAX, APPLY) NAME = (NUMBER),
enum class HeadKey : uint16_t { HEADKIT_CONFIG_HEAD_KEYS(HEADKIT_CONFIG_HEAD_KEY_ENUM) };
enum class AxisField : uint8_t { HEADKIT_CONFIG_AXIS_FIELDS(HEADKIT_CONFIG_AXIS_FIELD_ENUM) };
#undef HEADKIT_CONFIG_HEAD_KEY_ENUM
#undef HEADKIT_CONFIG_AXIS_FIELD_ENUM

struct ConfigKeyInfo {
  uint16_t id = 0;
  const char* group = "";  // "alt", "az_left", "az_right", "geometry", "camera" or ""
  const char* field = "";  // the name after the group's dot
  ConfigType type = ConfigType::real;
  const char* unit = "";
  float min = 0, max = 0;  // inclusive
  ConfigApply apply = ConfigApply::live;
};

namespace detail {
inline constexpr size_t kAxesForKeys = 3;  // kAxisNames: alt, az_left, az_right
}

// A per-axis key's id, and back: the axis (-1 for a head key) and the field.
constexpr uint16_t axis_key(int axis, AxisField f) {
  return static_cast<uint16_t>(((axis + 1) << 8) | static_cast<uint8_t>(f));
}
constexpr int axis_of_key(uint16_t id) {
  return (id >> 8) >= 1 && (id >> 8) <= static_cast<int>(detail::kAxesForKeys) ? (id >> 8) - 1 : -1;
}
constexpr AxisField field_of_key(uint16_t id) { return static_cast<AxisField>(id & 0xFFu); }

namespace detail {
#define HEADKIT_CONFIG_COUNT(...) +1  // NOLINT(bugprone-macro-parentheses): a term of a sum, by design
inline constexpr size_t kHeadKeyCount = 0 HEADKIT_CONFIG_HEAD_KEYS(HEADKIT_CONFIG_COUNT);
inline constexpr size_t kAxisFieldCount = 0 HEADKIT_CONFIG_AXIS_FIELDS(HEADKIT_CONFIG_COUNT);
#undef HEADKIT_CONFIG_COUNT

struct ConfigKeyTable {
  ConfigKeyInfo keys[kHeadKeyCount + kAxesForKeys * kAxisFieldCount];
};

constexpr ConfigKeyTable make_config_key_table() {
  ConfigKeyTable t{};
  size_t n = 0;
#define HEADKIT_CONFIG_HEAD_KEY_INFO(NAME, ID, GROUP, FIELD, TYPE, UNIT, MIN, MAX, APPLY) \
  t.keys[n++] = ConfigKeyInfo{(ID), (GROUP), (FIELD), ConfigType::TYPE, (UNIT), (MIN), (MAX), ConfigApply::APPLY};
  HEADKIT_CONFIG_HEAD_KEYS(HEADKIT_CONFIG_HEAD_KEY_INFO)
#undef HEADKIT_CONFIG_HEAD_KEY_INFO
  for (size_t axis = 0; axis < kAxesForKeys; ++axis) {
#define HEADKIT_CONFIG_AXIS_KEY_INFO(NAME, NUMBER, TYPE, UNIT, MIN, MAX, APPLY)  \
  t.keys[n++] = ConfigKeyInfo{axis_key(static_cast<int>(axis), AxisField::NAME), \
                              kAxisNames[axis],                                  \
                              #NAME,                                             \
                              ConfigType::TYPE,                                  \
                              (UNIT),                                            \
                              (MIN),                                             \
                              (MAX),                                             \
                              ConfigApply::APPLY};
    HEADKIT_CONFIG_AXIS_FIELDS(HEADKIT_CONFIG_AXIS_KEY_INFO)
#undef HEADKIT_CONFIG_AXIS_KEY_INFO
  }
  return t;
}
}  // namespace detail

// Every key, head keys first, then alt's, az_left's and az_right's (the order a saved
// record lists them in, and the order a load applies them: the loop rate before the gains
// it bounds).
inline constexpr detail::ConfigKeyTable kConfigKeyTable = detail::make_config_key_table();
inline constexpr size_t kConfigKeyCount = sizeof kConfigKeyTable.keys / sizeof kConfigKeyTable.keys[0];
static_assert(detail::kAxesForKeys == sizeof kAxisNames / sizeof kAxisNames[0], "a key set per axis");

// The key with this id, or nullptr.
constexpr const ConfigKeyInfo* config_key(uint16_t id) {
  for (const ConfigKeyInfo& k : kConfigKeyTable.keys) {
    if (k.id == id) return &k;
  }
  return nullptr;
}
// Its index in the table (kConfigKeyCount if none).
constexpr size_t config_key_index(uint16_t id) {
  for (size_t i = 0; i < kConfigKeyCount; ++i) {
    if (kConfigKeyTable.keys[i].id == id) return i;
  }
  return kConfigKeyCount;
}

constexpr bool config_ids_unique() {
  for (size_t i = 0; i < kConfigKeyCount; ++i) {
    for (size_t j = i + 1; j < kConfigKeyCount; ++j) {
      if (kConfigKeyTable.keys[i].id == kConfigKeyTable.keys[j].id) return false;
    }
  }
  return true;
}
static_assert(config_ids_unique(), "a key id names one key");

// A value's 32 bits, and back.
constexpr uint32_t config_bits(float v) { return __builtin_bit_cast(uint32_t, v); }
constexpr uint32_t config_bits(int32_t v) { return static_cast<uint32_t>(v); }
constexpr float config_real(uint32_t bits) { return __builtin_bit_cast(float, bits); }
constexpr int32_t config_integer(uint32_t bits) { return static_cast<int32_t>(bits); }

// Whether `bits` is a value of the key's type within its range (a finite float, a whole
// number, 0 or 1); NaN fails every comparison.
constexpr bool config_value_in_range(const ConfigKeyInfo& k, uint32_t bits) {
  switch (k.type) {
    case ConfigType::real: {
      const float v = config_real(bits);
      return v >= k.min && v <= k.max;
    }
    case ConfigType::integer: {
      const int32_t v = config_integer(bits);
      return static_cast<float>(v) >= k.min && static_cast<float>(v) <= k.max;
    }
    case ConfigType::boolean: return bits == 0 || bits == 1;
  }
  return false;
}

// The head's geometry and camera: the keys the firmware's pixel fixation (and its
// fixed-point head geometry) runs on, in the order of their hash and of GeometryReport.
inline constexpr HeadKey kGeometryKeys[] = {
    HeadKey::geometry_neck_offset_mm,     HeadKey::geometry_left_offset_mm, HeadKey::geometry_right_offset_mm,
    HeadKey::geometry_alt_offset_mm,      HeadKey::geometry_az_offset_mm,   HeadKey::geometry_max_alt_rad,
    HeadKey::geometry_max_az_rad,         HeadKey::camera_focal_px,         HeadKey::camera_aspect,
    HeadKey::camera_centre_x_px,          HeadKey::camera_centre_y_px,      HeadKey::camera_measured_px_per_deg_x,
    HeadKey::camera_measured_px_per_deg_y};
inline constexpr size_t kGeometryKeyCount = sizeof kGeometryKeys / sizeof kGeometryKeys[0];

namespace detail {
constexpr bool same_text(const char* a, const char* b) {
  while (*a != 0 && *a == *b) ++a, ++b;
  return *a == *b;
}
}  // namespace detail

constexpr bool geometry_keys_are_every_geometry_and_camera_key() {
  size_t in_groups = 0;
  for (const ConfigKeyInfo& k : kConfigKeyTable.keys) {
    if (!detail::same_text(k.group, "geometry") && !detail::same_text(k.group, "camera")) continue;
    ++in_groups;
    bool listed = false;
    for (HeadKey g : kGeometryKeys) listed = listed || static_cast<uint16_t>(g) == k.id;
    if (!listed) return false;
  }
  return in_groups == kGeometryKeyCount;
}
static_assert(geometry_keys_are_every_geometry_and_camera_key(),
              "kGeometryKeys lists each key of the geometry and camera groups once");

// The geometry's identity: CRC-32C of the keys' 32-bit values (as the controller reads
// them back, each little-endian) in kGeometryKeys' order. Equal hashes: the same values
// bit for bit; the host takes the head's hash once it has checked the values agree
// with its own (host/device/geometry_check.hpp) and sends it with every pixel target.
constexpr uint32_t geometry_hash(const uint32_t (&bits)[kGeometryKeyCount]) {
  uint8_t bytes[kGeometryKeyCount * 4] = {};
  for (size_t i = 0; i < kGeometryKeyCount; ++i) {
    for (size_t b = 0; b < 4; ++b) bytes[i * 4 + b] = static_cast<uint8_t>(bits[i] >> (8 * b));
  }
  return crc32c(bytes, sizeof bytes);
}

// One key into the schema hash: its id, name, type, unit, range and when it applies.
constexpr void fold_config_key(wire::Hasher& h, const ConfigKeyInfo& k) {
  h.word(k.id);
  h.name(k.group);
  h.name(k.field);
  h.byte(static_cast<uint8_t>(k.type));
  h.name(k.unit);
  h.word(config_bits(k.min));
  h.word(config_bits(k.max));
  h.byte(static_cast<uint8_t>(k.apply));
}
// The table into the schema hash, key by key.
constexpr void fold_config_keys(wire::Hasher& h) {
  h.name("ConfigKeys");
  for (const ConfigKeyInfo& k : kConfigKeyTable.keys) fold_config_key(h, k);
}

}  // namespace headkit::protocol
