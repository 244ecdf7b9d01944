#include "tools/command_registry.hpp"

#include <map>

namespace redmill::cli {
namespace {

std::map<std::string, CommandSetup>& registry() {
  static std::map<std::string, CommandSetup> commands;
  return commands;
}

}  // namespace

bool register_command(const std::string& name, CommandSetup setup) {
  registry()[name] = std::move(setup);
  return true;
}

void setup_all_commands(CLI::App& root) {
  for (auto& [name, setup] : registry()) setup(root);  // sorted by name for --help
}

}  // namespace redmill::cli
