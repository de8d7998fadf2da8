// The cfgail subcommands. Each Add*Command registers its options and a callback on `app`; the
// callbacks are thin: parse, call data/ or train/ or bench/, print.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace cfgail::app {

void AddDemosCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
// `command_line` (the whole call, as a shell would take it) is what run.json records
void AddTrainCommand(CLI::App& app, const std::string& command_line);
void AddEvalCommand(CLI::App& app);
void AddRefitCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);

}  // namespace cfgail::app
