// SPDX-License-Identifier: MIT
#include "config_view.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "headkit/device/config_keys.hpp"
#include "headkit/error.hpp"

namespace headkit::cli {
namespace {

using protocol::ConfigType;

constexpr double kDegPerRad = 180.0 / M_PI;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

ShownKey shown_of(const protocol::ConfigKeyInfo& k) {
  ShownKey s{&k, device::config_key_name(k), k.unit, 1.0};
  const std::string unit = k.unit;
  // The angle units, and the name's unit suffix with them.
  const std::pair<const char*, const char*> angle_units[] = {
      {"rad", "deg"}, {"rad/s", "deg/s"}, {"rad/s^2", "deg/s^2"}};
  const std::pair<const char*, const char*> suffixes[] = {
      {"_rad", "_deg"}, {"_rad_s", "_deg_s"}, {"_rad_s2", "_deg_s2"}};
  for (size_t i = 0; i < 3; ++i) {
    if (unit != angle_units[i].first) continue;
    s.unit = angle_units[i].second;
    s.scale = kDegPerRad;
    const std::string from = suffixes[i].first;
    if (ends_with(s.name, from)) s.name = s.name.substr(0, s.name.size() - from.size()) + suffixes[i].second;
  }
  return s;
}

constexpr int kFloatDigits = 6, kTextDigits = 9, kExactDigits = 17;

std::string number_text(double v, int digits = 9) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace

const std::vector<ShownKey>& shown_keys() {
  static const std::vector<ShownKey> keys = [] {
    std::vector<ShownKey> all;
    for (const protocol::ConfigKeyInfo& k : protocol::kConfigKeyTable.keys) all.push_back(shown_of(k));
    return all;
  }();
  return keys;
}

const ShownKey& shown_key_named(const std::string& name) {
  for (const ShownKey& k : shown_keys()) {
    if (k.name == name) return k;
  }
  for (const ShownKey& k : shown_keys()) {
    if (device::config_key_name(*k.info) == name) {
      throw InvalidArgument("'" + name + "': the CLI takes angles in degrees: the key is " + k.name);
    }
  }
  throw InvalidArgument("no configuration key '" + name + "' (`headkit config show` lists them)");
}

const char* applies_text(const protocol::ConfigKeyInfo& info) {
  return info.apply == protocol::ConfigApply::next_boot ? "next boot" : "live";
}

Json shown_json(const ShownKey& key, double v) {
  switch (key.info->type) {
    case ConfigType::boolean: return Json(v != 0.0);
    case ConfigType::integer: return Json(static_cast<int64_t>(std::llround(v)));
    case ConfigType::real: break;
  }
  // The fewest digits that give the same float back (the head keeps floats): -45, not
  // the -45.00000125 that the degrees of the float nearest -pi/4 are, and what a file
  // of them imports is what was exported.
  const auto wire = static_cast<float>(v / key.scale);
  for (int digits = kFloatDigits; digits < kExactDigits; ++digits) {
    const double shorter = std::stod(number_text(v, digits));
    if (static_cast<float>(shorter / key.scale) == wire) return Json(shorter);
  }
  return Json(v);
}

std::string shown_text(const ShownKey& key, double v) {
  const Json j = shown_json(key, v);
  return j.is_number_float() ? number_text(j.get<double>(), kTextDigits) : j.dump();
}

std::string refusal_text(const ShownKey& key, double shown, const device::CommandRefused& e) {
  return key.name + " = " + shown_text(key, shown) + (key.unit.empty() ? "" : " " + key.unit) +
         ": the head refused it: " + device::nak_reason_name(e.reason()) + " (" +
         protocol::nak_name(static_cast<uint8_t>(e.reason())) + ")";
}

double si_value_of(const ShownKey& key, const Json& value) {
  const std::string what = key.name + " = " +
                           (value.is_number() ? number_text(value.get<double>(), kExactDigits) : value.dump()) + ": ";
  double shown = 0;
  if (key.info->type == ConfigType::boolean) {
    if (!value.is_boolean()) throw InvalidArgument(what + "a bool key takes true or false");
    shown = value.get<bool>() ? 1.0 : 0.0;
  } else {
    if (!value.is_number()) throw InvalidArgument(what + "not a number");
    shown = value.get<double>();
    if (key.info->type == ConfigType::integer && shown != std::floor(shown)) {
      throw InvalidArgument(what + "not a whole number");
    }
  }
  const double si = shown / key.scale;
  try {
    device::config_bits_of(*key.info, si);  // the table's type and range
  } catch (const InvalidArgument&) {
    std::ostringstream range;
    range << what << "outside the key's range [" << shown_text(key, key.info->min * key.scale) << ", "
          << shown_text(key, key.info->max * key.scale) << "]" << (key.unit.empty() ? "" : " " + key.unit);
    throw InvalidArgument(range.str());
  }
  return si;
}

double parse_shown_value(const ShownKey& key, const std::string& text) {
  if (key.info->type == ConfigType::boolean) {
    if (text == "true" || text == "1") return si_value_of(key, Json(true)) * key.scale;
    if (text == "false" || text == "0") return si_value_of(key, Json(false)) * key.scale;
    throw InvalidArgument(key.name + " = " + text + ": a bool key takes true or false");
  }
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw InvalidArgument(key.name + " = " + text + ": not a finite number");
  }
  si_value_of(key, Json(v));
  return v;
}

std::vector<std::pair<const ShownKey*, double>> read_all(device::HeadClient& head) {
  std::vector<std::pair<const ShownKey*, double>> out;
  for (const ShownKey& k : shown_keys())
    out.emplace_back(&k, head.config_get(device::config_key_name(*k.info)) * k.scale);
  return out;
}

Json read_key_value_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument("cannot read " + path);
  Json doc;
  try {
    doc = Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw InvalidArgument(path + " is not JSON: " + e.what());
  }
  if (!doc.is_object()) throw InvalidArgument(path + ": not a JSON object of key -> value");
  return doc;
}

Json config_object(const std::vector<std::pair<const ShownKey*, double>>& values) {
  Json o = Json::object();
  for (const auto& [key, v] : values) o[key->name] = shown_json(*key, v);
  return o;
}

}  // namespace headkit::cli
