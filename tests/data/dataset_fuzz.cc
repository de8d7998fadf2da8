// Fuzz harness for dataset reading: damaged copies of small datasets (bit flips, random bytes,
// truncation, superblock and object-header damage, metadata.json damage), in the three kinds of
// file the reader meets (cfgail's with a recorded checksum, cfgail's without, and h5py's default
// unchecksummed format without), read by ReadDataset in this process and, every few cases, by
// `cfgail inspect`. Every outcome must be success or one clean Error (for the CLI: exit 1 and one
// stderr line); a crash or hang fails the run. Prints the outcome counts.
//
// usage: dataset_fuzz --seconds S [--seed N] [--cli CFGAIL_BINARY] [--cli-every K] [--work DIR]
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/data/episode_hdf5.h"
#include "cfgail/data/minari_dataset.h"
#include "dataset_fixtures.h"

namespace cfgail::data {
namespace {

struct Options {
  double seconds = 30;
  uint64_t seed = 1;
  std::string cli;
  int cli_every = 5;
  // tmpfs where there is one: every case writes (and fsyncs) two files
  fs::path work =
      (fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path()) /
      "cfgail_dataset_fuzz";
};

// one intact dataset: its two files' bytes
struct Base {
  std::string name;
  std::string hdf5;
  std::string metadata;
};

// the three kinds of file, from two short episodes (metadata dominates the bytes)
std::vector<Base> MakeBases(const fs::path& work) {
  const std::vector<Episode> episodes = {MakeEpisode(25, 5, 1), MakeEpisode(25, 3, 2)};
  const fs::path dir = work / "base";
  fs::remove_all(dir);
  WriteDataset(dir, MakeInfo(25), episodes);
  Json metadata = ReadJsonFile(MetadataPath(dir));
  const std::string ours = ReadFile(Hdf5Path(dir));
  const std::string with_checksum = metadata.dump(2);
  metadata.erase("main_data_sha256");
  metadata.erase("written_by");
  const std::string third_party = EncodeEpisodes(episodes, Hdf5Format::kEarliest, "");
  return {{"checksummed", ours, with_checksum},
          {"no-sha256", ours, metadata.dump(2)},
          {"h5py-format", third_party, metadata.dump(2)}};
}

// offsets just past the HDF5 structure signatures in `bytes` (object headers, B-trees, heaps)
std::vector<size_t> SignatureOffsets(const std::string& bytes) {
  std::vector<size_t> offsets;
  for (const char* signature : {"OHDR", "OCHK", "TREE", "HEAP", "SNOD", "GCOL", "FRHP", "FHDB",
                                "BTHD", "BTLF", "EAHD", "EAIB", "EADB", "FAHD", "FADB"}) {
    for (size_t at = bytes.find(signature); at != std::string::npos;
         at = bytes.find(signature, at + 1)) {
      offsets.push_back(at + 4);
    }
  }
  return offsets;
}

// one damage of `bytes`; returns its name
std::string Mutate(std::string& bytes, std::mt19937_64& rng, bool is_hdf5) {
  const auto below = [&](size_t n) { return n == 0 ? 0 : size_t(rng() % n); };
  if (bytes.empty()) return "empty";
  const std::vector<size_t> signatures = is_hdf5 ? SignatureOffsets(bytes) : std::vector<size_t>{};
  switch (below(is_hdf5 ? 5 : 3)) {
    case 0:
      for (size_t flips = 1 + below(8); flips > 0; --flips) {
        bytes[below(bytes.size())] ^= char(1 << below(8));
      }
      return "bit flips";
    case 1: {
      const size_t at = below(bytes.size());
      for (size_t i = at; i < std::min(bytes.size(), at + 1 + below(16)); ++i)
        bytes[i] = char(rng());
      return "random bytes";
    }
    case 2:
      bytes.resize(below(bytes.size()));
      return "truncation";
    case 3:
      for (int i = 0; i < 1 + int(below(4)); ++i)
        bytes[below(std::min<size_t>(96, bytes.size()))] = char(rng());
      return "superblock";
    default: {
      if (signatures.empty()) return "header (none)";
      const size_t at = signatures[below(signatures.size())];
      for (int i = 0; i < 1 + int(below(4)); ++i) {
        const size_t where = std::min(bytes.size() - 1, at + below(64));
        bytes[where] = char(rng());
      }
      return "object header";
    }
  }
}

// runs `cfgail inspect dir`: "" when it exits 0, or 1 with one stderr line, else what went wrong
std::string InspectProblem(const std::string& cli, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const pid_t child = fork();
  if (child == 0) {
    const int out = open("/dev/null", O_WRONLY);
    const int errfd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(errfd, STDERR_FILENO);
    alarm(60);
    execl(cli.c_str(), cli.c_str(), "inspect", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  const std::string text = ReadFile(err);
  if (WIFSIGNALED(status)) return "cfgail killed by signal " + std::to_string(WTERMSIG(status));
  const int code = WEXITSTATUS(status);
  if (code == 0) return "";
  const size_t newline = text.find('\n');
  if (code != 1 || text.rfind("cfgail: error: ", 0) != 0 || newline + 1 != text.size()) {
    return "exit " + std::to_string(code) + ", stderr: " + text;
  }
  return "";
}

// the in-process outcome: "ok", "error", "contained crash", "contained timeout"; throws on others
std::string ReadOutcome(const fs::path& dir) {
  try {
    ReadDataset(dir);
    return "ok";
  } catch (const Error& e) {
    const std::string message = e.what();
    if (message.find("corrupt HDF5 file (validation timed out") != std::string::npos) {
      return "contained timeout";
    }
    return message.find("corrupt HDF5 file (validation") != std::string::npos ? "contained crash"
                                                                              : "error";
  }
}

Options ParseOptions(int argc, char** argv) {
  Options options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--seconds")
      options.seconds = std::stod(value);
    else if (flag == "--seed")
      options.seed = std::stoull(value);
    else if (flag == "--cli")
      options.cli = value;
    else if (flag == "--cli-every")
      options.cli_every = std::stoi(value);
    else if (flag == "--work")
      options.work = value;
    else
      throw Error("dataset_fuzz: unknown flag " + flag);
  }
  return options;
}

int Run(const Options& options) {
  const std::vector<Base> bases = MakeBases(options.work);
  std::map<std::string, long> counts;
  long cases = 0, cli_runs = 0, failures = 0;
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(long(options.seconds * 1000));
  for (; std::chrono::steady_clock::now() < end; ++cases) {
    // one damaged dataset: mostly the HDF5 file, sometimes metadata.json
    std::mt19937_64 rng(options.seed * 1000003 + cases);
    const Base& base = bases[rng() % bases.size()];
    std::string hdf5 = base.hdf5, metadata = base.metadata;
    const bool damage_json = rng() % 6 == 0;
    const std::string kind =
        damage_json ? "json " + Mutate(metadata, rng, false) : Mutate(hdf5, rng, true);
    const fs::path dir = options.work / "case";
    fs::remove_all(dir);
    WriteFileAtomic(Hdf5Path(dir), hdf5);
    WriteFileAtomic(MetadataPath(dir), metadata);
    // in this process (a crash or hang ends the run: alarm), then now and then through the CLI
    alarm(120);
    const std::string outcome = ReadOutcome(dir);
    alarm(0);
    ++counts[base.name + " / " + outcome];
    if (!options.cli.empty() && cases % options.cli_every == 0) {
      ++cli_runs;
      const std::string problem = InspectProblem(options.cli, dir);
      if (!problem.empty()) {
        ++failures;
        const fs::path kept = options.work / ("failure_" + std::to_string(cases));
        fs::remove_all(kept);
        fs::rename(dir, kept);
        std::printf("FAIL case %ld (%s, %s): %s (kept in %s)\n", cases, base.name.c_str(),
                    kind.c_str(), problem.c_str(), kept.c_str());
      }
    }
  }
  std::printf("dataset_fuzz: %ld cases, %ld through cfgail inspect, %ld failures\n", cases,
              cli_runs, failures);
  for (const auto& [outcome, count] : counts) std::printf("  %-40s %ld\n", outcome.c_str(), count);
  return failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace cfgail::data

int main(int argc, char** argv) {
  try {
    return cfgail::data::Run(cfgail::data::ParseOptions(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dataset_fuzz: %s\n", e.what());
    return 2;
  }
}
