// The cfgail subcommands. Each Add*Command registers its options and a callback on `app`; the
// callbacks are thin: parse, call data/ or train/ or bench/, print.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "cfgail/data/episode.h"
#include "cfgail/viz/episode_video.h"

namespace cfgail::app {

void AddDemosCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
// `command_line` (the whole call, as a shell would take it) is what run.json records
void AddTrainCommand(CLI::App& app, const std::string& command_line);
void AddEvalCommand(CLI::App& app);
void AddRefitCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);

// A --seed: a decimal integer from 0 to 2^64 - 1 (CLI11 alone would store a larger one as
// 2^64 - 1 while run.json records the typed text).
inline CLI::Validator SeedRange() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (text.empty() || error != std::errc() || stop != end) {
          return "expected an integer from 0 to 18446744073709551615, got " + text;
        }
        return "";
      },
      "UINT64", "SEED");
}

// Videos (render_command.cc), shared by `cfgail render` and `cfgail demos --video`.
// The episodes as viz/ replays them; d[i] (may be absent) is D along episodes[i].
std::vector<viz::ShownEpisode> ShownEpisodes(const std::vector<data::Episode>& episodes,
                                             const std::vector<std::vector<float>>& d = {});
// --frames, --width, --height and --camera into `options`.
void AddVideoOptions(CLI::App& cmd, viz::VideoOptions& options);
// "wrote <path>" for each output, then episodes, success, frames, size, seconds and frames/s.
void PrintVideoSummary(const viz::VideoOptions& options, const viz::VideoSummary& summary,
                       const std::vector<data::Episode>& episodes);

}  // namespace cfgail::app
