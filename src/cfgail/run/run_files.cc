#include "cfgail/run/run_files.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/gzip.h"
#include "cfgail/env/goal_env.h"

namespace cfgail::run {
using train::Metrics;
using train::RewardSamples;

void WriteCsv(const std::filesystem::path& path, const std::vector<std::string>& columns,
              const std::vector<Metrics>& rows) {
  std::ostringstream out;
  out << std::setprecision(8);
  for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (const Metrics& row : rows) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (c) out << ",";
      const auto it = row.find(columns[c]);
      if (it != row.end() && std::isfinite(it->second)) out << it->second;
    }
    out << "\n";
  }
  WriteFileAtomic(path, out.str());
}

namespace {

// run.json 0 -> 1: "run_id" and "blas_core" named everywhere, "" where unknown
void NameIdAndCores(Json& run) {
  if (!run.contains("run_id")) run["run_id"] = "";
  if (!run.contains("blas_core")) run["blas_core"] = "";
  if (!run.contains("resumes")) return;
  for (Json& resume : run["resumes"]) {
    if (resume.is_object() && !resume.contains("blas_core")) resume["blas_core"] = "";
  }
}

}  // namespace

const FileFormat& RunFileFormat() {
  static const FileFormat format{"run.json", {&NameIdAndCores}};
  return format;
}

Json ReadRunFile(const std::filesystem::path& path) {
  const bool exists = std::filesystem::exists(path);
  return Migrate(exists ? ReadJsonFile(path) : Json::object(), RunFileFormat(), path.string());
}

std::string ReadRunId(const std::filesystem::path& path) {
  return JsonGet<std::string>(ReadRunFile(path), "run_id", path.string());
}

namespace {

// the epoch of row `n` of samples.csv.gz, "<epoch>,<source>,<d>" with epoch >= 1, a known source
// and a number d; an Error naming the file and the row otherwise
int SampleEpoch(const std::string& line, const std::filesystem::path& path, int n) {
  std::istringstream fields(line);
  std::string epoch, source, d, rest;
  std::getline(fields, epoch, ',');
  std::getline(fields, source, ',');
  std::getline(fields, d, ',');
  const bool more = static_cast<bool>(std::getline(fields, rest));
  const bool known = source == "expert" || source == "policy" || source == "counterfactual";
  char* end = nullptr;
  const long e = std::strtol(epoch.c_str(), &end, 10);
  const bool whole = !epoch.empty() && *end == '\0' && e >= 1 && e <= 1000000;
  std::strtod(d.c_str(), &end);
  if (!whole || !known || d.empty() || *end != '\0' || more) {
    throw Error(path.string() + ": row " + std::to_string(n) + " is '" + line.substr(0, 80) +
                "': expected epoch,source,d (an epoch from 1, expert/policy/counterfactual, a "
                "number)");
  }
  return static_cast<int>(e);
}

// the rows of samples.csv.gz after its header, each checked, with their epochs
std::vector<std::pair<int, std::string>> SampleRows(const std::filesystem::path& path) {
  std::istringstream text(Gunzip(ReadFile(path), path.string()));
  std::string line;
  std::getline(text, line);
  if (line != "epoch,source,d") {
    throw Error(path.string() + ": header '" + line.substr(0, 80) + "', expected 'epoch,source,d'");
  }
  std::vector<std::pair<int, std::string>> rows;
  while (std::getline(text, line)) {
    rows.emplace_back(SampleEpoch(line, path, static_cast<int>(rows.size()) + 1), line);
  }
  return rows;
}

}  // namespace

void CheckRewardSamples(const std::filesystem::path& path) {
  if (std::filesystem::exists(path)) SampleRows(path);
}

void AppendRewardSamples(const std::filesystem::path& path, int epoch,
                         const RewardSamples& samples) {
  // the rows of earlier epochs (a resumed run redoes the epochs after its checkpoint)
  std::string text = "epoch,source,d\n";
  if (!std::filesystem::exists(path)) {
    // a run begun by an older binary kept one rewards/epoch_<k>.csv (source,d) per epoch
    for (int k = 1; k < epoch; ++k) {
      const std::filesystem::path old =
          path.parent_path() / ("epoch_" + std::to_string(k) + ".csv");
      if (!std::filesystem::exists(old)) continue;
      std::istringstream rows(ReadFile(old));
      std::string line;
      std::getline(rows, line);  // header
      while (std::getline(rows, line)) text += std::to_string(k) + "," + line + "\n";
    }
  } else {
    for (const auto& [row_epoch, line] : SampleRows(path)) {
      if (row_epoch < epoch) text += line + "\n";
    }
  }
  // this epoch's samples, in the order expert, policy, counterfactual
  std::ostringstream out;
  out << std::setprecision(6);
  for (float d : samples.expert) out << epoch << ",expert," << d << "\n";
  for (float d : samples.policy) out << epoch << ",policy," << d << "\n";
  for (float d : samples.counterfactual) out << epoch << ",counterfactual," << d << "\n";
  WriteFileAtomic(path, Gzip(text + out.str()));
}

void WriteTrajectoryRewards(const std::filesystem::path& path,
                            const std::map<std::string, std::vector<float>>& by_kind) {
  std::ostringstream out;
  out << std::setprecision(6) << "kind,t,d\n";
  for (const auto& [kind, values] : by_kind) {
    for (size_t t = 0; t < values.size(); ++t) out << kind << "," << t << "," << values[t] << "\n";
  }
  WriteFileAtomic(path, out.str());
}

std::pair<double, double> MeanStd(const std::vector<float>& values) {
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  double sum = 0.0, sumsq = 0.0;
  for (float v : values) sum += v, sumsq += static_cast<double>(v) * v;
  const double mean = sum / values.size();
  return {mean, std::sqrt(std::max(0.0, sumsq / values.size() - mean * mean))};
}

}  // namespace cfgail::run
