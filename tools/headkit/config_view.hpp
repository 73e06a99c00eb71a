// SPDX-License-Identifier: MIT
// The persistent configuration as the CLI shows it (`headkit config ...`): the table's keys
// (protocol/config_keys.hpp) under names in the units a person reads, degrees for every
// angle key (`alt.soft_min_rad` is `alt.soft_min_deg` here, rad/s is deg/s, rad/s^2 is
// deg/s^2); everything else in the table's own unit. A file of `config export` is a JSON
// object of these names to values (bools true/false), which `config import` checks whole
// against the table before it sends anything.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "headkit/device/config_keys.hpp"
#include "headkit/device/errors.hpp"
#include "headkit/device/head_client.hpp"
#include "output.hpp"

namespace headkit::cli {

struct ShownKey {
  const protocol::ConfigKeyInfo* info;
  std::string name;  // as shown: degrees in the name of an angle key
  std::string unit;  // as shown
  double scale;      // shown value = table value x scale
};

// Every key, in the table's order.
const std::vector<ShownKey>& shown_keys();
// InvalidArgument naming `name` if it is no key (and the degree spelling for a radian one).
const ShownKey& shown_key_named(const std::string& name);
// "live" or "next boot".
const char* applies_text(const protocol::ConfigKeyInfo& info);

// A shown value as JSON: a bool, a whole number, or a real.
Json shown_json(const ShownKey& key, double shown_value);
// The same as text: "-45", "40.000002", "true".
std::string shown_text(const ShownKey& key, double shown_value);
// A refusal by the head, in shown units: "alt.soft_min_deg = -50 deg: the head refused it: ...".
std::string refusal_text(const ShownKey& key, double shown_value, const device::CommandRefused& refusal);
// A value typed at the command line ("true", "-30", "0.25"), checked like a file's value.
double parse_shown_value(const ShownKey& key, const std::string& text);
// A file's or typed value in shown units to the table's (SI) unit, checked against the key's
// type and range: InvalidArgument naming the key, the value and what it takes.
double si_value_of(const ShownKey& key, const Json& value);

// A file of key -> value (config export's, a host geometry file): InvalidArgument naming
// the path if it cannot be read, is not JSON or is not one JSON object.
Json read_key_value_file(const std::string& path);

// Every key as the head holds it now, shown: (key, shown value) in the table's order.
std::vector<std::pair<const ShownKey*, double>> read_all(device::HeadClient& head);
Json config_object(const std::vector<std::pair<const ShownKey*, double>>& values);

}  // namespace headkit::cli
