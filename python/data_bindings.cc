// python: Minari-layout datasets. read_dataset -> {"info": {...}, "episodes": [...]}, each episode
// a dict in Minari's EpisodeData shape (id, seed, observations {observation, achieved_goal,
// desired_goal} [T+1, ...], actions [T, 4], rewards, terminations, truncations [T], infos
// {success [T+1]}); write_dataset takes the same episode dicts. Validation is the data module's.
#include <pybind11/stl.h>

#include <cstring>

#include "cfgail/data/minari_dataset.h"
#include "cfgail/train/rollout.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace cfgail::python {
namespace {

template <typename T>
py::array_t<T> Rows(const std::vector<T>& values, py::ssize_t rows) {
  const py::ssize_t cols = rows ? static_cast<py::ssize_t>(values.size()) / rows : 0;
  return ToArray(std::vector<T>(values), {rows, cols});
}
template <typename T>
py::array_t<T> Flat(const std::vector<T>& values) {
  return ToArray(std::vector<T>(values), {static_cast<py::ssize_t>(values.size())});
}
// a bool array of 0/1 bytes
py::array Bools(const std::vector<uint8_t>& values) { return Flat(values).attr("astype")("bool"); }

py::dict EpisodeToDict(const data::Episode& e, int id) {
  const py::ssize_t obs_rows = e.Steps() + 1;
  py::dict obs, infos, d;
  obs["observation"] = Rows(e.observations, obs_rows);
  obs["achieved_goal"] = Rows(e.achieved_goals, obs_rows);
  obs["desired_goal"] = Rows(e.desired_goals, obs_rows);
  if (!e.success.empty()) infos["success"] = Bools(e.success);
  d["id"] = id;
  d["seed"] = e.seed;
  d["total_steps"] = e.Steps();
  d["observations"] = obs;
  d["actions"] = Rows(e.actions, e.Steps());
  d["rewards"] = Flat(e.rewards);
  d["terminations"] = Bools(e.terminations);
  d["truncations"] = Bools(e.truncations);
  d["infos"] = infos;
  return d;
}

// one [rows, cols] (cols -1: any) or [rows] field of an episode dict, flattened
std::vector<double> Field(const py::dict& d, const char* key, const std::string& where,
                          std::vector<py::ssize_t> shape) {
  if (!d.contains(key)) throw py::value_error(where + ": missing key '" + key + "'");
  const Doubles a = CheckedArray(d[key], where + "['" + key + "']", shape);
  std::vector<double> v(static_cast<size_t>(a.size()));
  std::memcpy(v.data(), a.data(), sizeof(double) * v.size());
  return v;
}
// a field of flags: each value must be 0 or 1 (False or True)
std::vector<uint8_t> Flags(const std::vector<double>& v, const std::string& name) {
  for (size_t k = 0; k < v.size(); ++k) {
    if (v[k] != 0.0 && v[k] != 1.0) {
      throw py::value_error(name + "[" + std::to_string(k) + "] is " +
                            py::repr(py::float_(v[k])).cast<std::string>() +
                            ": expected 0 or 1 (False or True)");
    }
  }
  return std::vector<uint8_t>(v.begin(), v.end());
}

data::Episode DictToEpisode(const py::handle& item, int i, const env::GoalEnv& env) {
  const std::string where = "episodes[" + std::to_string(i) + "]";
  if (!py::isinstance<py::dict>(item)) throw py::value_error(where + ": expected a dict");
  const py::dict d = py::reinterpret_borrow<py::dict>(item);
  if (!d.contains("observations") || !py::isinstance<py::dict>(d["observations"])) {
    throw py::value_error(where + ": expected a dict 'observations'");
  }
  const py::dict obs = d["observations"].cast<py::dict>();
  data::Episode e;
  e.obs_dim = env.ObsDim();
  e.goal_dim = env.GoalDim();
  e.action_dim = env.ActionDim();
  e.seed = d.contains("seed") ? d["seed"].cast<uint64_t>() : 0;
  e.actions = Field(d, "actions", where, {-1, e.action_dim});
  const py::ssize_t steps = static_cast<py::ssize_t>(e.actions.size()) / e.action_dim;
  const std::string obs_where = where + "['observations']";
  e.observations = Field(obs, "observation", obs_where, {steps + 1, e.obs_dim});
  e.achieved_goals = Field(obs, "achieved_goal", obs_where, {steps + 1, e.goal_dim});
  e.desired_goals = Field(obs, "desired_goal", obs_where, {steps + 1, e.goal_dim});
  e.rewards = Field(d, "rewards", where, {steps});
  e.terminations = Flags(Field(d, "terminations", where, {steps}), where + "['terminations']");
  e.truncations = Flags(Field(d, "truncations", where, {steps}), where + "['truncations']");
  if (d.contains("infos") && py::isinstance<py::dict>(d["infos"])) {
    const py::dict infos = d["infos"].cast<py::dict>();
    if (infos.contains("success")) {
      e.success = Flags(Field(infos, "success", where + "['infos']", {steps + 1}),
                        where + "['infos']['success']");
    }
  }
  return e;
}

py::dict ReadDataset(const std::string& path, const std::string& env_name) {
  const data::Dataset dataset = data::ReadDataset(path, env_name);
  py::dict info;
  info["dataset_id"] = dataset.info.dataset_id;
  info["env_name"] = dataset.info.env_name;
  info["algorithm_name"] = dataset.info.algorithm_name;
  info["author"] = dataset.info.author;
  info["total_episodes"] = dataset.episodes.size();
  py::list episodes;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    episodes.append(EpisodeToDict(dataset.episodes[i], static_cast<int>(i)));
  }
  py::dict result;
  result["info"] = info;
  result["episodes"] = episodes;
  return result;
}

void WriteDataset(const std::string& path, const py::list& episodes, const std::string& env_name,
                  const std::string& algorithm_name, bool force) {
  const std::unique_ptr<env::GoalEnv> env = env::MakeEnv(env_name);
  std::vector<data::Episode> converted;
  for (size_t i = 0; i < episodes.size(); ++i) {
    converted.push_back(DictToEpisode(episodes[i], static_cast<int>(i), *env));
  }
  const auto overwrite = force ? data::Overwrite::kOwnDataset : data::Overwrite::kNever;
  data::WriteDataset(path, train::DatasetInfoFor(*env, algorithm_name), converted, overwrite);
}

}  // namespace

void BindData(py::module_& m) {
  m.def("read_dataset", &ReadDataset, py::arg("path"), py::arg("env") = "",
        "Read and validate the Minari-layout dataset in path/data; returns {'info', 'episodes'}");
  m.def("write_dataset", &WriteDataset, py::arg("path"), py::arg("episodes"), py::arg("env"),
        py::arg("algorithm_name") = "python", py::arg("force") = false,
        "Write episode dicts (read_dataset's shape) as a Minari-layout dataset at path/data");
}

}  // namespace cfgail::python
