// The `redmill` command line: subcommands register themselves (tools/cmd_*.cpp).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <utility>

#include "modal/atomic_write.hpp"
#include "modal/version.hpp"
#include "tools/command_registry.hpp"
#include "tools/interface_listing.hpp"
#include "tools/ranks/ranks.hpp"

namespace {

// The command's exit code and the one-line error to print ("" when none).
std::pair<int, std::string> run_command(int argc, char** argv) {
  CLI::App app{
      "redmill: from impact-test campaigns to the best redundant angle gamma along a "
      "robot milling path"};
  // The second line says whether `mpirun -np N redmill optimize|placement` can share the work.
  app.set_version_flag("--version", std::string("redmill ") + std::string(redmill::version()) +
                                        "\n" + redmill::cli::ranks::version_text());
  app.require_subcommand(1);
  redmill::cli::setup_all_commands(app);
  // Hidden (not a CLI11 option, so not in --help): what tests/tools/interface_doc_test.cpp reads.
  if (argc == 2 && std::string_view(argv[1]) == "--list-interface") {
    std::cout << redmill::cli::list_interface(app);
    return {0, ""};
  }
  if (argc > 1 && argv[1][0] != '-') {
    const std::string name = argv[1];
    const auto known =
        app.get_subcommands([&name](CLI::App* sub) { return sub->get_name() == name; });
    if (known.empty()) return {2, "unknown subcommand '" + name + "' (see redmill --help)"};
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return {app.exit(e), ""};  // --help, --version
    // A usage error is one line and exit 2, like every other bad input.
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    return {2, message + " (see redmill --help)"};
  } catch (const redmill::cli::CommandError& e) {
    return {e.exit_code, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  }
  return {0, ""};
}

}  // namespace

int main(int argc, char** argv) {
  redmill::remove_temporaries_on_signals();
  // Under an MPI launcher every rank runs the command; they agree on one exit code and rank 0
  // prints the error (tools/ranks/ranks.hpp).
  const auto refused = redmill::cli::ranks::start(argc, argv);
  const auto [local_code, local_message] =
      refused ? std::pair<int, std::string>{2, *refused} : run_command(argc, argv);
  return redmill::cli::ranks::finish(local_code, local_message);
}
