// Parsing the command line the same way in every app: --help prints and exits
// 0, a bad option prints CLI11's message and exits 2 (the exit status the
// README promises for bad options).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>

namespace frustra::app {

// The exit status to return now, or nothing when the options are good.
inline std::optional<int> parse_command_line(CLI::App& cli, int argc, char** argv) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return 2;
  }
  return std::nullopt;
}

}  // namespace frustra::app
