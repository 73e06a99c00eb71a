// SPDX-License-Identifier: MIT
// config import FILE: the keys of a JSON object (config export's) set on the head. The
// whole file is checked against the table first (an unknown key, a wrong type, a value out
// of range: an error naming the key, and nothing sent); if the head still refuses one,
// the keys already set are put back as they were, and the error says so.
#include <sstream>

#include "commands/config_commands.hpp"
#include "config_view.hpp"
#include "head_link.hpp"
#include "headkit/device/config_keys.hpp"
#include "headkit/device/errors.hpp"
#include "headkit/error.hpp"

namespace headkit::cli {
namespace {

struct Setting {
  const ShownKey* key;
  double si;
};

// Sets each, in passes: a pair such as a soft limit's min and max may have to go in the
// other order (the head takes only min < max at every step). Returns the settings the
// head refused in the last pass that made no progress, empty when all went in; `done`
// gets those it took, in order.
std::vector<std::pair<Setting, std::string>> set_in_passes(device::HeadClient& head, std::vector<Setting> todo,
                                                           std::vector<Setting>& done) {
  std::vector<std::pair<Setting, std::string>> refused;
  while (!todo.empty()) {
    refused.clear();
    std::vector<Setting> again;
    for (const Setting& s : todo) {
      try {
        head.config_set(device::config_key_name(*s.key->info), s.si);
        done.push_back(s);
      } catch (const device::CommandRefused& e) {
        again.push_back(s);
        refused.emplace_back(s, refusal_text(*s.key, s.si * s.key->scale, e));
      }
    }
    if (again.size() == todo.size()) return refused;
    todo = again;
  }
  return {};
}

}  // namespace

void add_config_import_command(CLI::App& config, Context& ctx) {
  auto path = std::make_shared<std::string>();
  auto* cmd = config.add_subcommand("import",
                                    "set the keys of FILE (a JSON object of key -> value, degrees; config export "
                                    "writes one) on the head now, all or none; `config save` keeps them");
  cmd->add_option("file", *path, "the JSON file to read")->required();
  cmd->callback([&ctx, path] {
    const Json doc = read_key_value_file(*path);
    // The whole file against the table before the head is reached.
    std::vector<Setting> settings;
    for (const auto& [name, value] : doc.items()) {
      try {
        const ShownKey& k = shown_key_named(name);
        settings.push_back({&k, si_value_of(k, value)});
      } catch (const InvalidArgument& e) {
        throw InvalidArgument(*path + ": " + e.what() + "; nothing was sent");
      }
    }

    auto head = connect_head(ctx, kConfigTelemetry_hz);
    std::vector<Setting> before;
    for (const Setting& s : settings) {
      before.push_back({s.key, head->config_get(device::config_key_name(*s.key->info))});
    }
    std::vector<Setting> done;
    const auto refused = set_in_passes(*head, settings, done);
    if (!refused.empty()) {
      // Put back what went in, by the values read before (in passes too, in reverse).
      std::vector<Setting> restore;
      for (auto it = done.rbegin(); it != done.rend(); ++it) {
        for (const Setting& b : before) {
          if (b.key == it->key) restore.push_back(b);
        }
      }
      std::vector<Setting> restored;
      const auto not_restored = set_in_passes(*head, restore, restored);
      std::string what = *path + ": " + refused.front().second;
      what += not_restored.empty()
                  ? "; the keys already set were put back as they were"
                  : "; and putting back the keys already set failed too: " + not_restored.front().second;
      throw Error(what);
    }
    ctx.emit({{"file", *path}, {"keys", settings.size()}, {"saved", false}},
             "imported " + std::to_string(settings.size()) + " keys from " + *path +
                 " (now; `headkit config save` keeps them)\n");
  });
}

}  // namespace headkit::cli
