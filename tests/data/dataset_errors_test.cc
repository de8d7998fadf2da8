// Every bad input is a clear Error naming the file, episode and field, and a failed write leaves
// no output behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"
#include "cfgail/data/minari_dataset.h"
#include "dataset_fixtures.h"
#include "tests/test_fixtures.h"

namespace cfgail::data {
namespace {

// a valid dataset of three 25-dim episodes (50, 37, 50 steps) in a fresh folder
fs::path WriteValid(const std::string& name) {
  const fs::path dir = FreshDir(name) / "demos";
  WriteDataset(dir, MakeInfo(25), MakeEpisodes(25));
  return dir;
}

void ExpectReadError(const fs::path& dir, std::initializer_list<std::string> parts) {
  ExpectError([&] { ReadDataset(dir); }, parts);
}

// folders and files

TEST(DatasetErrorsTest, MissingFolder) {
  ExpectReadError(FreshDir("missing") / "nothing", {"nothing", "missing"});
}

TEST(DatasetErrorsTest, FolderWithoutData) {
  ExpectReadError(FreshDir("no_data"), {"no_data/data", "missing"});
}

TEST(DatasetErrorsTest, MissingMetadata) {
  const fs::path dir = WriteValid("no_metadata");
  fs::remove(MetadataPath(dir));
  ExpectReadError(dir, {"metadata.json", "missing"});
}

TEST(DatasetErrorsTest, MissingHdf5) {
  const fs::path dir = WriteValid("no_hdf5");
  fs::remove(Hdf5Path(dir));
  ExpectReadError(dir, {"main_data.hdf5", "missing"});
}

TEST(DatasetErrorsTest, GarbageHdf5) {
  const fs::path dir = WriteValid("garbage_hdf5");
  WriteFileAtomic(Hdf5Path(dir), "this is not an HDF5 file");
  ExpectReadError(dir, {"main_data.hdf5", "damaged (sha256 ", "metadata.json records"});
  RecordChecksum(dir);
  ExpectReadError(dir, {"main_data.hdf5", "not a readable HDF5 file"});
  EditMetadata(dir, "main_data_sha256", nullptr);
  ExpectReadError(dir, {"main_data.hdf5", "not a readable HDF5 file"});
}

TEST(DatasetErrorsTest, FlippedByteFailsTheChecksumBeforeParsing) {
  const fs::path dir = WriteValid("flipped_byte");
  std::string bytes = ReadFile(Hdf5Path(dir));
  bytes[bytes.size() / 2] ^= 0x10;
  WriteFileAtomic(Hdf5Path(dir), bytes);
  ExpectReadError(dir, {"main_data.hdf5", "damaged (sha256 " + Sha256Hex(bytes)});
}

TEST(DatasetErrorsTest, ChecksumNotHex) {
  const fs::path dir = WriteValid("checksum_not_hex");
  EditMetadata(dir, "main_data_sha256", "abc");
  ExpectReadError(dir, {"metadata.json", "main_data_sha256", "64 hex digits"});
}

TEST(DatasetErrorsTest, EmptyDataset) {
  const fs::path dir = WriteValid("empty");
  EditMetadata(dir, "total_episodes", 0);
  EditMetadata(dir, "total_steps", 0);
  ExpectReadError(dir, {"metadata.json", "has no episodes"});
}

TEST(DatasetErrorsTest, TruncatedHdf5) {
  const fs::path dir = WriteValid("truncated_hdf5");
  fs::resize_file(Hdf5Path(dir), fs::file_size(Hdf5Path(dir)) / 2);
  ExpectReadError(dir, {"main_data.hdf5"});
}

TEST(DatasetErrorsTest, UnreadableMetadataJson) {
  const fs::path dir = WriteValid("bad_json");
  WriteFileAtomic(MetadataPath(dir), "{ \"dataset_id\": ");
  ExpectReadError(dir, {"metadata.json", "not valid JSON"});
}

// metadata.json content

TEST(DatasetErrorsTest, MetadataMissingKey) {
  const fs::path dir = WriteValid("metadata_key");
  Json metadata = ReadJsonFile(MetadataPath(dir));
  metadata.erase("total_steps");
  WriteJsonFile(MetadataPath(dir), metadata);
  ExpectReadError(dir, {"metadata.json", "total_steps"});
}

TEST(DatasetErrorsTest, MetadataSpaceNotEncoded) {
  const fs::path dir = WriteValid("metadata_space");
  EditMetadata(dir, "action_space", "{\"type\": \"Box\", \"shape\": [4, 2]}");
  ExpectReadError(dir, {"metadata.json", "action_space", "Box of shape [dim]"});
  EditMetadata(dir, "observation_space", "{not json");
  ExpectReadError(dir, {"metadata.json", "observation_space", "JSON-encoded"});
}

TEST(DatasetErrorsTest, MetadataEpisodeCountTooLarge) {
  const fs::path dir = WriteValid("count_large");
  EditMetadata(dir, "total_episodes", 4);
  ExpectReadError(dir, {"main_data.hdf5", "episode_3", "missing group"});
}

TEST(DatasetErrorsTest, MetadataEpisodeCountTooSmall) {
  const fs::path dir = WriteValid("count_small");
  EditMetadata(dir, "total_episodes", 2);
  ExpectReadError(dir, {"main_data.hdf5", "holds 3 episode groups", "total_episodes 2"});
}

TEST(DatasetErrorsTest, MetadataTotalStepsDiffers) {
  const fs::path dir = WriteValid("steps_differ");
  EditMetadata(dir, "total_steps", 150);
  ExpectReadError(dir, {"main_data.hdf5", "holds 137 steps", "total_steps 150"});
}

TEST(DatasetErrorsTest, OtherEnv) {
  const fs::path dir = WriteValid("other_env");
  ExpectError([&] { ReadDataset(dir, "FetchSlide"); },
              {"metadata.json", "FetchPush-v4", "FetchSlide"});
}

TEST(DatasetErrorsTest, TaskDimensionsAreChecked) {
  // a dataset of obs_dim 25 that claims FetchReach (obs_dim 10)
  const fs::path dir = WriteValid("task_dims");
  std::string spec = ReadJsonFile(MetadataPath(dir))["env_spec"];
  spec.replace(spec.find("FetchPush-v4"), 12, "FetchReach-v4");
  EditMetadata(dir, "env_spec", spec);
  for (const std::string env : {"", "FetchReach"}) {
    ExpectError([&] { ReadDataset(dir, env); },
                {"metadata.json", "FetchReach-v4 has obs 10", "give obs 25"});
  }
  ExpectError(
      [&] {
        WriteDataset(FreshDir("task_dims_write"), MakeInfo(25, "FetchReach"), MakeEpisodes(25));
      },
      {"FetchReach-v4 has obs 10", "give obs 25"});
}

// HDF5 content

TEST(DatasetErrorsTest, MissingEpisodeGroup) {
  const fs::path dir = WriteValid("missing_episode");
  EditHdf5(dir, [](hid_t file) { ASSERT_GE(H5Ldelete(file, "episode_1", H5P_DEFAULT), 0); });
  ExpectReadError(dir, {"main_data.hdf5", "episode_1", "missing group"});
}

TEST(DatasetErrorsTest, MissingObservationsGroup) {
  const fs::path dir = WriteValid("missing_observations");
  EditHdf5(dir, [](hid_t file) {
    ASSERT_GE(H5Ldelete(file, "episode_2/observations", H5P_DEFAULT), 0);
  });
  ExpectReadError(dir, {"main_data.hdf5", "episode_2/observations", "missing group"});
}

TEST(DatasetErrorsTest, MissingField) {
  const fs::path dir = WriteValid("missing_field");
  EditHdf5(dir,
           [](hid_t file) { ASSERT_GE(H5Ldelete(file, "episode_0/truncations", H5P_DEFAULT), 0); });
  ExpectReadError(dir, {"main_data.hdf5", "episode_0/truncations", "missing field"});
}

TEST(DatasetErrorsTest, MissingAttribute) {
  const fs::path dir = WriteValid("missing_attribute");
  EditHdf5(dir, [](hid_t file) {
    ASSERT_GE(H5Adelete_by_name(file, "episode_1", "total_steps", H5P_DEFAULT), 0);
  });
  ExpectReadError(dir, {"main_data.hdf5", "episode_1/", "total_steps", "missing"});
}

TEST(DatasetErrorsTest, ActionsOneRowShort) {
  const fs::path dir = WriteValid("short_actions");
  EditHdf5(dir, [](hid_t file) {
    ReplaceDoubles(file, "episode_0/actions", std::vector<double>(49 * 4, 0.1), {49, 4});
  });
  ExpectReadError(dir,
                  {"main_data.hdf5", "episode_0/actions", "expected shape [50, 4], got [49, 4]"});
}

TEST(DatasetErrorsTest, ObsDimDiffersBetweenEpisodes) {
  const fs::path dir = WriteValid("obs_dim");
  EditHdf5(dir, [](hid_t file) {
    ReplaceDoubles(file, "episode_1/observations/observation", std::vector<double>(38 * 10, 0.1),
                   {38, 10});
  });
  ExpectReadError(dir, {"main_data.hdf5", "episode_1/observations/observation",
                        "expected shape [38, 25], got [38, 10]"});
}

TEST(DatasetErrorsTest, ObsDimDiffersFromMetadata) {
  // a task whose dimensions the reader cannot know, so the HDF5 shapes must catch it
  const fs::path dir = FreshDir("obs_dim_metadata") / "demos";
  WriteDataset(dir, MakeInfo(25, "CustomTask"), MakeEpisodes(25));
  std::string space = ReadJsonFile(MetadataPath(dir))["observation_space"];
  const std::string shape = "\"shape\": [25]";
  ASSERT_NE(space.find(shape), std::string::npos);
  space.replace(space.find(shape), shape.size(), "\"shape\": [10]");
  EditMetadata(dir, "observation_space", space);
  ExpectReadError(dir, {"main_data.hdf5", "episode_0/observations/observation",
                        "expected shape [51, 10], got [51, 25]"});
}

TEST(DatasetErrorsTest, NanInRewards) {
  const fs::path dir = WriteValid("nan_rewards");
  EditHdf5(dir, [](hid_t file) {
    std::vector<double> rewards(50, -1.0);
    rewards[7] = std::nan("");
    ReplaceDoubles(file, "episode_2/rewards", rewards, {50});
  });
  ExpectReadError(dir, {"main_data.hdf5", "episode_2/rewards", "non-finite", "[7, 0]"});
}

TEST(DatasetErrorsTest, InfInGoals) {
  const fs::path dir = WriteValid("inf_goal");
  EditHdf5(dir, [](hid_t file) {
    std::vector<double> goals(51 * 3, 0.5);
    goals[3 * 4 + 1] = HUGE_VAL;
    ReplaceDoubles(file, "episode_0/observations/desired_goal", goals, {51, 3});
  });
  ExpectReadError(dir, {"episode_0/observations/desired_goal", "non-finite", "[4, 1]"});
}

TEST(DatasetErrorsTest, FlagsNotBool) {
  const fs::path dir = WriteValid("flags_float");
  EditHdf5(dir, [](hid_t file) {
    ReplaceDoubles(file, "episode_1/terminations", std::vector<double>(37, 0.0), {37});
  });
  ExpectReadError(dir, {"episode_1/terminations", "expected dtype bool"});
}

// writing

TEST(DatasetErrorsTest, WriteRejectsNanAndLeavesNothing) {
  const fs::path parent = FreshDir("write_nan");
  std::vector<Episode> episodes = MakeEpisodes(25);
  episodes[2].actions[13] = std::nan("");
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), episodes); },
              {"episode_2/actions", "non-finite", "[3, 1]"});
  EXPECT_TRUE(fs::is_empty(parent));
}

TEST(DatasetErrorsTest, ActionsOutsideTheActionSpaceAreRejected) {
  const fs::path parent = FreshDir("write_big_action");
  std::vector<Episode> episodes = MakeEpisodes(25);
  episodes[1].actions[6] = 1e30;
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), episodes); },
              {"episode_1/actions", "must be in [-1, 1]", "at step 1"});
  EXPECT_TRUE(fs::is_empty(parent));
}

TEST(DatasetErrorsTest, WriteRejectsInconsistentShapes) {
  const fs::path parent = FreshDir("write_shape");
  std::vector<Episode> episodes = MakeEpisodes(25);
  episodes[1].observations.pop_back();
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), episodes); },
              {"episode_1/observations/observation", "expected 38 x 25 values"});
  episodes = MakeEpisodes(25);
  episodes[0].obs_dim = 10;
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), episodes); },
              {"episode_0", "obs_dim"});
  episodes = {MakeEpisode(25, 51, 0)};
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), episodes); },
              {"episode_0/rewards", "max_episode_steps"});
  EXPECT_TRUE(fs::is_empty(parent));
}

TEST(DatasetErrorsTest, FailedWriteKeepsTheOldDataset) {
  const fs::path dir = WriteValid("keep_old");
  std::vector<Episode> episodes = MakeEpisodes(25);
  episodes[0].truncations[3] = 2;
  ExpectError([&] { WriteDataset(dir, MakeInfo(25), episodes); }, {"episode_0/truncations"});
  EXPECT_EQ(ReadDataset(dir).episodes.size(), 3u);
}

TEST(DatasetErrorsTest, WriteUnderAFileLeavesNothing) {
  const fs::path parent = FreshDir("write_under_file");
  WriteFileAtomic(parent / "file", "not a folder");
  ExpectError([&] { WriteDataset(parent / "file" / "demos", MakeInfo(25), MakeEpisodes(25)); },
              {"file/demos", "cannot write dataset", "Not a directory"});
  EXPECT_EQ(Names(parent), std::vector<std::string>{"file"});
}

TEST(DatasetErrorsTest, WriteOntoAFileIsRefused) {
  const fs::path parent = FreshDir("write_onto_file");
  WriteFileAtomic(parent / "demos", "a file where the dataset folder should go");
  for (const Overwrite overwrite : {Overwrite::kNever, Overwrite::kOwnDataset}) {
    ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), MakeEpisodes(25), overwrite); },
                {"demos", "exists and is not a folder"});
  }
  EXPECT_EQ(Names(parent), std::vector<std::string>{"demos"});
  EXPECT_EQ(ReadFile(parent / "demos"), "a file where the dataset folder should go");
}

TEST(DatasetErrorsTest, ForeignDataFolderIsNeverReplaced) {
  // `--out .` in a project whose data/ is not a dataset, and a Minari dataset cfgail did not write
  const fs::path dir = FreshDir("foreign");
  WriteFileAtomic(dir / "data" / "notes.txt", "kept");
  const fs::path minari = WriteValid("foreign_minari");
  EditMetadata(minari, "written_by", nullptr);
  const std::string hdf5_bytes = ReadFile(Hdf5Path(minari));
  for (const Overwrite overwrite : {Overwrite::kNever, Overwrite::kOwnDataset}) {
    ExpectError([&] { WriteDataset(dir, MakeInfo(25), MakeEpisodes(25), overwrite); },
                {dir.string() + "/data", "not a dataset written by cfgail", "not replaced"});
    ExpectError([&] { WriteDataset(minari, MakeInfo(25), MakeEpisodes(25), overwrite); },
                {"not a dataset written by cfgail"});
  }
  EXPECT_EQ(Names(dir / "data"), std::vector<std::string>{"notes.txt"});
  EXPECT_EQ(ReadFile(dir / "data" / "notes.txt"), "kept");
  EXPECT_EQ(ReadFile(Hdf5Path(minari)), hdf5_bytes);
  EXPECT_EQ(Names(dir.parent_path() / "cfgail_data_test_foreign_minari"),
            std::vector<std::string>{"demos"});
}

TEST(DatasetErrorsTest, OwnDatasetIsReplacedOnlyWhenAllowed) {
  const fs::path dir = WriteValid("own");
  const std::string old_bytes = ReadFile(Hdf5Path(dir));
  ExpectError([&] { WriteDataset(dir, MakeInfo(25), {MakeEpisode(25, 20, 5)}); },
              {dir.string() + "/data", "a dataset exists already", "--force"});
  EXPECT_EQ(ReadFile(Hdf5Path(dir)), old_bytes);
  WriteDataset(dir, MakeInfo(25), {MakeEpisode(25, 20, 5)}, Overwrite::kOwnDataset);
  EXPECT_EQ(ReadDataset(dir).episodes.size(), 1u);
}

TEST(DatasetErrorsTest, FullDiskLeavesTheOldDatasetAndNoStaging) {
  const SmallTmpfs disk("dataset_errors");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs (needs root)";
  const fs::path dir = disk.dir() / "demos";
  WriteDataset(dir, MakeInfo(25), {MakeEpisode(25, 5, 1)});
  std::vector<Episode> many;
  for (int i = 0; i < 20; ++i) many.push_back(MakeEpisode(25, 50, i));
  ExpectError([&] { WriteDataset(dir, MakeInfo(25), many, Overwrite::kOwnDataset); },
              {"main_data.hdf5", "No space left on device"});
  EXPECT_EQ(Names(disk.dir()), std::vector<std::string>{"demos"});
  EXPECT_EQ(ReadDataset(dir).episodes.size(), 1u);
  ExpectError([&] { WriteDataset(disk.dir() / "new", MakeInfo(25), many); },
              {"No space left on device"});
  EXPECT_EQ(Names(disk.dir()), std::vector<std::string>{"demos"});
}

TEST(DatasetErrorsTest, WriteRejectsNoEpisodes) {
  const fs::path parent = FreshDir("write_none");
  ExpectError([&] { WriteDataset(parent / "demos", MakeInfo(25), {}); },
              {"demos", "no episodes to write"});
  EXPECT_TRUE(fs::is_empty(parent));
}

}  // namespace
}  // namespace cfgail::data
