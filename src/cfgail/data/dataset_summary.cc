// Summarise: the numbers `cfgail inspect` shows for a validated dataset.
#include "cfgail/data/minari_dataset.h"

namespace cfgail::data {

DatasetSummary Summarise(const Dataset& dataset) {
  DatasetSummary summary;
  summary.env = dataset.info.env_name;
  summary.episodes = static_cast<int>(dataset.episodes.size());
  summary.obs_dim = dataset.info.obs_dim;
  summary.goal_dim = dataset.info.goal_dim;
  summary.action_dim = dataset.info.action_dim;
  // totals over episodes, then means
  int successes = 0;
  double returns = 0.0;
  for (const Episode& episode : dataset.episodes) {
    summary.steps += episode.Steps();
    successes += episode.FinalSuccess() ? 1 : 0;
    for (double reward : episode.rewards) returns += reward;
  }
  if (summary.episodes > 0) {
    summary.success_rate = static_cast<double>(successes) / summary.episodes;
    summary.mean_return = returns / summary.episodes;
  }
  return summary;
}

Json SummaryToJson(const DatasetSummary& summary) {
  return Json{{"env", summary.env},
              {"episodes", summary.episodes},
              {"steps", summary.steps},
              {"obs_dim", summary.obs_dim},
              {"goal_dim", summary.goal_dim},
              {"action_dim", summary.action_dim},
              {"success_rate", summary.success_rate},
              {"mean_return", summary.mean_return}};
}

}  // namespace cfgail::data
