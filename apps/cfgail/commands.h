// The cfgail subcommands. Each Add*Command registers its options and a callback on `app`; the
// callbacks are thin: parse, call data/ or train/ or bench/, print.
#pragma once

#include <CLI/CLI.hpp>

namespace cfgail::app {

void AddDemosCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);

}  // namespace cfgail::app
