#pragma once
// Each tools/cmd_*.cpp registers its subcommand here at static-initialisation time, so adding a
// command touches no shared file. Commands are thin: parse options, call the library, print.
#include <functional>
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace redmill::cli {

// Thrown by commands for bad input; main prints the message and exits with `exit_code`.
struct CommandError : std::runtime_error {
  explicit CommandError(const std::string& message, int exit_code = 2)
      : std::runtime_error(message), exit_code(exit_code) {}
  int exit_code;
};

// `setup` adds the subcommand (and its callback) to the root app.
using CommandSetup = std::function<void(CLI::App& root)>;

bool register_command(const std::string& name, CommandSetup setup);
void setup_all_commands(CLI::App& root);

}  // namespace redmill::cli
