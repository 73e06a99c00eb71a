// headkit: the command line of the host library. Degrees and mm at this interface.
#include <CLI/CLI.hpp>
#include <cctype>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "headkit/error.hpp"

namespace {

// CLI11 renders some errors over two lines; scripts get exactly one.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// CLI11 takes "-12.7" as a number, but "-.5" as a short option: spell it "-0.5".
std::vector<std::string> normalized_arguments(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = argc - 1; i >= 1; --i) {  // CLI11 wants them in reverse order
    std::string a = argv[i];
    if (a.size() > 2 && a[0] == '-' && a[1] == '.' && std::isdigit(static_cast<unsigned char>(a[2]))) {
      a.insert(1, "0");
    }
    args.push_back(a);
  }
  return args;
}

// "headkit loc2tool: ..." when the error happened inside a subcommand.
std::string prefix_for(const CLI::App& app) {
  std::string prefix = "headkit";
  for (const CLI::App* sub : app.get_subcommands()) prefix += " " + sub->get_name();
  return prefix + ": ";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"headkit: kinematics, cameras and stereo for the Rochester two-camera head on a PUMA arm.\n"
               "Angles in degrees, lengths in mm, pixels in the physical (column, row) order."};
  app.set_version_flag("--version", "headkit 0.1.0");
  app.require_subcommand(1);
  app.fallthrough();
  headkit::cli::Context ctx;
  app.add_flag("--json", ctx.json, "print one JSON document (the scripting contract) instead of text");
  auto* port = app.add_option("--port", ctx.port, "the head's serial port or pseudo-terminal (device commands)");
  auto* sim = app.add_flag("--sim", ctx.sim, "device commands: start the simulated head (headkit-sim) and use it");
  auto* qemu = app.add_flag("--qemu", ctx.qemu, "device commands: start the Cortex-M4 image under QEMU and use it");
  port->excludes(sim)->excludes(qemu);
  sim->excludes(qemu);

  headkit::cli::add_kinematics_commands(app, ctx);
  headkit::cli::add_vision_commands(app, ctx);
  headkit::cli::add_demo_command(app, ctx);
  headkit::cli::add_device_commands(app, ctx);
  headkit::cli::add_stream_commands(app, ctx);
  headkit::cli::add_flash_command(app, ctx);
  headkit::cli::add_session_command(app, ctx);
  headkit::cli::add_tune_command(app, ctx);

  // CLI11 would only say "a subcommand is required"; name the word it did not know.
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') {
      // A global option's value is not a command word.
      const CLI::Option* option = word.rfind("--", 0) == 0 && word.find('=') == std::string::npos
                                      ? app.get_option_no_throw(word)
                                      : nullptr;
      if (option != nullptr && option->get_expected_min() > 0) ++i;
      continue;
    }
    const auto known = app.get_subcommands([&word](const CLI::App* sub) { return sub->get_name() == word; });
    if (known.empty()) {
      std::cerr << "headkit: unknown command '" << word << "' (headkit --help lists them)\n";
      return 2;
    }
    break;
  }

  try {
    std::vector<std::string> args = normalized_arguments(argc, argv);
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << prefix_for(app) << one_line(e.what()) << "\n";
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  } catch (const headkit::Error& e) {
    std::cerr << prefix_for(app) << one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
