// Round trips, determinism, metadata format and checksums, staging, third-party files,
// summaries, and h5py reading our files.
#include "cfgail/data/minari_dataset.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"
#include "cfgail/data/episode_hdf5.h"
#include "dataset_fixtures.h"
#include "tests/test_fixtures.h"

namespace cfgail::data {
namespace {

void ExpectSameEpisode(const Episode& a, const Episode& b) {
  EXPECT_EQ(a.obs_dim, b.obs_dim);
  EXPECT_EQ(a.goal_dim, b.goal_dim);
  EXPECT_EQ(a.action_dim, b.action_dim);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.achieved_goals, b.achieved_goals);
  EXPECT_EQ(a.desired_goals, b.desired_goals);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.terminations, b.terminations);
  EXPECT_EQ(a.truncations, b.truncations);
  EXPECT_EQ(a.success, b.success);
}

void ExpectRoundTrip(int obs_dim, const std::string& env_name) {
  const fs::path dir = FreshDir("round_trip_" + std::to_string(obs_dim)) / "demos";
  const DatasetInfo info = MakeInfo(obs_dim, env_name);
  const std::vector<Episode> episodes = MakeEpisodes(obs_dim);
  WriteDataset(dir, info, episodes);
  const Dataset read = ReadDataset(dir, env_name);
  EXPECT_EQ(read.info.dataset_id, info.dataset_id);
  EXPECT_EQ(read.info.env_name, info.env_name);
  EXPECT_EQ(read.info.algorithm_name, info.algorithm_name);
  EXPECT_EQ(read.info.author, info.author);
  EXPECT_EQ(read.info.obs_dim, obs_dim);
  EXPECT_EQ(read.info.goal_dim, 3);
  EXPECT_EQ(read.info.action_dim, 4);
  EXPECT_EQ(read.info.max_episode_steps, 50);
  ASSERT_EQ(read.episodes.size(), episodes.size());
  for (size_t i = 0; i < episodes.size(); ++i) ExpectSameEpisode(read.episodes[i], episodes[i]);
}

TEST(MinariDatasetTest, RoundTripPushObsDim25) { ExpectRoundTrip(25, "FetchPush"); }

TEST(MinariDatasetTest, RoundTripReachObsDim10) { ExpectRoundTrip(10, "FetchReach"); }

TEST(MinariDatasetTest, EpisodesWithoutSuccessRoundTrip) {
  const fs::path dir = FreshDir("no_success");
  std::vector<Episode> episodes = MakeEpisodes(25);
  for (Episode& episode : episodes) episode.success.clear();
  WriteDataset(dir, MakeInfo(25), episodes);
  const Dataset read = ReadDataset(dir);
  ASSERT_EQ(read.episodes.size(), 3u);
  EXPECT_TRUE(read.episodes[0].success.empty());
  EXPECT_EQ(read.episodes[1].actions, episodes[1].actions);
}

TEST(MinariDatasetTest, WritingTwiceGivesIdenticalFiles) {
  const fs::path first = FreshDir("twice_a");
  const fs::path second = FreshDir("twice_b");
  WriteDataset(first, MakeInfo(25), MakeEpisodes(25));
  WriteDataset(second, MakeInfo(25), MakeEpisodes(25));
  EXPECT_EQ(ReadFile(Hdf5Path(first)), ReadFile(Hdf5Path(second)));
  EXPECT_EQ(ReadFile(MetadataPath(first)), ReadFile(MetadataPath(second)));
}

TEST(MinariDatasetTest, RewriteReplacesOnlyTheDataFolder) {
  const fs::path dir = FreshDir("rewrite");
  WriteFileAtomic(dir / "README", "kept");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  WriteDataset(dir, MakeInfo(25), {MakeEpisode(25, 20, 5)}, Overwrite::kOwnDataset);
  const Dataset read = ReadDataset(dir);
  ASSERT_EQ(read.episodes.size(), 1u);
  EXPECT_EQ(read.episodes[0].Steps(), 20);
  EXPECT_EQ(ReadFile(dir / "README"), "kept");
  // nothing but the dataset and the unrelated file, no staging leftovers next to it
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
    entries += entry.path().filename().string().rfind(".cfgail_data_test_rewrite", 0) == 0;
  }
  EXPECT_EQ(entries, 0);
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"README", "data"}));
}

TEST(MinariDatasetTest, StagingOfDeadWritersIsRemovedOnWrite) {
  const fs::path dir = FreshDir("stale_staging") / "demos";
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const fs::path stale = StagingSibling(dir, dead, 0);
  WriteFileAtomic(stale / "data" / "main_data.hdf5", "half a file");
  // a user's folder of the staging pattern (no cfgail tag) stays
  const fs::path users = dir.parent_path() / (".demos.tmp" + std::to_string(dead) + "_1");
  WriteFileAtomic(users / "notes.txt", "mine");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  EXPECT_EQ(Names(dir.parent_path()), (std::vector<std::string>{users.filename(), "demos"}));
}

TEST(MinariDatasetTest, LongDatasetNames) {
  const fs::path dir = FreshDir("long") / std::string(243, 'd');
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  EXPECT_EQ(ReadDataset(dir).episodes.size(), 3u);
}

TEST(MinariDatasetTest, FilesCarryChecksums) {
  // metadata.json records the file's digest; the superblock is version 3 (format bounds 1.10)
  const fs::path dir = FreshDir("checksums");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  const Json metadata = ReadJsonFile(MetadataPath(dir));
  EXPECT_EQ(metadata["main_data_sha256"], Sha256HexOfFile(Hdf5Path(dir)));
  EXPECT_EQ(metadata["written_by"], "cfgail");
  const std::string bytes = ReadFile(Hdf5Path(dir));
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), "\x89HDF\r\n\x1a\n");
  EXPECT_EQ(int(bytes[8]), 3);
}

TEST(MinariDatasetTest, ThirdPartyFilesWithoutChecksumAreRead) {
  // h5py's default format and no main_data_sha256: read through the contained validation pass
  const fs::path dir = FreshDir("third_party");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  const std::string bytes = EncodeEpisodes(MakeEpisodes(25), Hdf5Format::kEarliest, "");
  EXPECT_EQ(int(bytes[8]), 0);
  WriteFileAtomic(Hdf5Path(dir), bytes);
  EditMetadata(dir, "main_data_sha256", nullptr);
  EditMetadata(dir, "written_by", nullptr);
  const Dataset read = ReadDataset(dir);
  ASSERT_EQ(read.episodes.size(), 3u);
  EXPECT_EQ(read.episodes[2].observations, MakeEpisodes(25)[2].observations);
}

TEST(MinariDatasetTest, MetadataFollowsMinari) {
  const fs::path dir = FreshDir("metadata");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  const Json metadata = ReadJsonFile(MetadataPath(dir));
  EXPECT_EQ(metadata["dataset_id"], "fetch/push/test-v0");
  EXPECT_EQ(metadata["minari_version"], "0.5.3");
  EXPECT_EQ(metadata["total_episodes"], 3);
  EXPECT_EQ(metadata["total_steps"], 137);
  EXPECT_EQ(metadata["data_format"], "hdf5");
  EXPECT_EQ(metadata["algorithm_name"], "scripted");
  EXPECT_EQ(metadata["author"], "cfgail tests");
  EXPECT_TRUE(metadata["dataset_size"].is_number());
  // spaces and env spec are JSON-encoded strings as Python's json.dumps writes them
  const std::string action_space = metadata["action_space"];
  EXPECT_EQ(action_space,
            "{\"type\": \"Box\", \"dtype\": \"float32\", \"shape\": [4], \"low\": [-1.0, -1.0, "
            "-1.0, -1.0], \"high\": [1.0, 1.0, 1.0, 1.0]}");
  const std::string observation_space = metadata["observation_space"];
  EXPECT_EQ(observation_space.rfind("{\"type\": \"Dict\", \"subspaces\": {\"achieved_goal\": "
                                    "{\"type\": \"Box\", \"dtype\": \"float64\", \"shape\": [3], "
                                    "\"low\": [-Infinity, -Infinity, -Infinity], \"high\": "
                                    "[Infinity, Infinity, Infinity]}",
                                    0),
            0u);
  const Json env_spec = Json::parse(metadata["env_spec"].get<std::string>());
  EXPECT_EQ(env_spec["id"], "FetchPush-v4");
  EXPECT_EQ(env_spec["max_episode_steps"], 50);
  EXPECT_EQ(env_spec["entry_point"], "gymnasium_robotics.envs.fetch.push:MujocoFetchPushEnv");
}

// without success flags (infos not recorded) success is the last step's sparse reward of 0
TEST(MinariDatasetTest, FinalSuccessWithoutFlagsIsTheLastSparseReward) {
  Episode e;
  e.rewards = {-1.0, -1.0, 0.0};
  EXPECT_TRUE(e.FinalSuccess());
  e.rewards.back() = -1.0;
  EXPECT_FALSE(e.FinalSuccess());
  e.success = {0, 0, 0, 1};  // flags, where present, decide
  EXPECT_TRUE(e.FinalSuccess());
}

TEST(MinariDatasetTest, EnvNamesMapToSpecIds) {
  EXPECT_EQ(EnvSpecId("FetchPickAndPlace"), "FetchPickAndPlace-v4");
  EXPECT_EQ(EnvNameFromSpecId("FetchSlide-v4"), "FetchSlide");
  EXPECT_EQ(EnvNameFromSpecId("FetchPush-v12"), "FetchPush");
  EXPECT_EQ(EnvNameFromSpecId("FetchPush"), "FetchPush");
  // cfgail's own Gymnasium envs (a dataset Minari's DataCollector recorded around one)
  EXPECT_EQ(EnvNameFromSpecId("cfgail/FetchReach-v0"), "FetchReach");
  EXPECT_EQ(EnvNameFromSpecId("other/FetchReach-v0"), "other/FetchReach");
  const fs::path dir = FreshDir("env_id");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  EXPECT_EQ(ReadDataset(dir, "FetchPush-v4").info.env_name, "FetchPush");
}

TEST(MinariDatasetTest, SummaryCountsStepsSuccessAndReturn) {
  Dataset dataset{MakeInfo(25), MakeEpisodes(25)};
  dataset.episodes[1].success.back() = 0;
  const DatasetSummary summary = Summarise(dataset);
  EXPECT_EQ(summary.env, "FetchPush");
  EXPECT_EQ(summary.episodes, 3);
  EXPECT_EQ(summary.steps, 137);
  EXPECT_EQ(summary.obs_dim, 25);
  EXPECT_EQ(summary.goal_dim, 3);
  EXPECT_EQ(summary.action_dim, 4);
  EXPECT_NEAR(summary.success_rate, 2.0 / 3.0, 1e-12);
  // -1 for the first half of each episode: 25, 18, 25 steps
  EXPECT_NEAR(summary.mean_return, -(25.0 + 18.0 + 25.0) / 3.0, 1e-12);
  const Json json = SummaryToJson(summary);
  EXPECT_EQ(json["steps"], 137);
  EXPECT_EQ(json["env"], "FetchPush");
  EXPECT_NEAR(json["success_rate"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(Summarise(Dataset{MakeInfo(25), {}}).success_rate, 0.0);
}

TEST(MinariDatasetTest, H5pyReadsOurFiles) {
  const fs::path dir = FreshDir("h5py");
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  const std::string command = std::string(CFGAIL_PYTHON) + " " + CFGAIL_SOURCE_DIR +
                              "/tests/data/read_with_h5py.py " + dir.string() + " 3 25 137";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace
}  // namespace cfgail::data
