// `cfgail bench [env|update|all]`: throughput tables, each row beside its limit.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench.h"
#include "cfgail/core/error.h"
#include "commands.h"

namespace cfgail::app {
namespace {

void PrintEnvTable(const Json& j) {
  std::printf("%-20s %16s %18s %8s\n", "task", "env steps/s", "limit steps/s", "ratio");
  for (const auto& [task, row] : j.at("tasks").items()) {
    std::printf("%-20s %16.0f %18.0f %8.3f\n", task.c_str(),
                row.at("env_steps_per_s").get<double>(), row.at("limit_steps_per_s").get<double>(),
                row.at("ratio").get<double>());
  }
}

// "12.3 ms"
std::string FormatMs(double ms) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f ms", ms);
  return text;
}

void PrintUpdateTable(const Json& j) {
  std::printf("OpenBLAS core: %s\n", j.at("blas_core").get<std::string>().c_str());
  std::printf("bf16 products: %s\n", j.at("bf16_products").get<std::string>().c_str());
  if (j.contains("bf16_skipped")) {
    std::printf("bf16 rows skipped: %s\n", j.at("bf16_skipped").get<std::string>().c_str());
  }
  std::printf("%-22s %12s   %s\n", "method", "updates/s", "time split (ms per update)");
  for (const auto& [method, row] : j.at("methods").items()) {
    std::string split;
    for (const auto& [part, ms] : row.at("split_ms").items()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%s %.3f  ", part.c_str(), ms.get<double>());
      split += buf;
    }
    std::printf("%-22s %12.1f   %s\n", method.c_str(), row.at("updates_per_s").get<double>(),
                split.c_str());
  }
  // each method's cycle by phase, largest first, beside its limit
  for (const auto& [method, cycle] : j.at("cycles").items()) {
    std::printf("\n%s: cycle %.1f ms, limit %.1f ms (limit/time %.2f), epoch of 50 cycles %.1f s\n",
                method.c_str(), cycle.at("cycle_ms").get<double>(),
                cycle.at("limit_ms").get<double>(), cycle.at("limit_ratio").get<double>(),
                cycle.at("epoch_s_at_50_cycles").get<double>());
    std::printf("  %-22s %10s %7s %8s %10s %11s\n", "phase", "ms/cycle", "share", "GFLOP",
                "limit ms", "limit/time");
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [phase, row] : cycle.at("phases").items()) {
      order.emplace_back(-row.at("ms").get<double>(), phase);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [negative_ms, phase] : order) {
      const Json& row = cycle.at("phases").at(phase);
      if (row.contains("limit_ms")) {
        std::printf("  %-22s %10.2f %6.1f%% %8.3f %10.2f %11.2f\n", phase.c_str(), -negative_ms,
                    100 * row.at("share").get<double>(), row.at("gflop").get<double>(),
                    row.at("limit_ms").get<double>(), row.at("limit_ratio").get<double>());
      } else {
        std::printf("  %-22s %10.2f %6.1f%% %8s %10s %11s\n", phase.c_str(), -negative_ms,
                    100 * row.at("share").get<double>(), "-", "-", "-");
      }
    }
    for (const auto& [phase, row] : cycle.at("epoch_phases").items()) {
      std::printf("  %-22s %10.2f ms per epoch (%.1f%% of an epoch)%s\n", phase.c_str(),
                  row.at("ms").get<double>(), 100 * row.at("share_of_epoch").get<double>(),
                  row.contains("limit_ms")
                      ? (", limit " + FormatMs(row.at("limit_ms").get<double>())).c_str()
                      : "");
    }
  }
  for (const char* key : {"act_one_us", "act_torch_us"}) {
    if (j.contains(key)) std::printf("%-22s %12.2f us\n", key, j.at(key).get<double>());
  }
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Throughput beside its limits: env steps/s vs raw mj_step (env); DDPG+HER updates/s vs its\n"
      "matrix products, and every method's training cycle (float32, and bf16=true per --bf16) "
      "split\n"
      "into its phases, each beside the time of its matrix products alone (update)");
  auto what = std::make_shared<std::string>("all");
  auto json = std::make_shared<bool>(false);
  auto options = std::make_shared<bench::BenchOptions>();
  cmd->add_option("what", *what, "env | update | all")
      ->check(CLI::IsMember({"env", "update", "all"}))
      ->capture_default_str();
  cmd->add_option("--seconds", options->seconds,
                  "Measuring time per row and repeat (a method's cycle row: this many cycles)")
      ->capture_default_str();
  cmd->add_option("--repeats", options->repeats, "Repeats per row (the median is reported)")
      ->capture_default_str();
  cmd->add_option("--bf16", options->bf16,
                  "update's bf16 rows: auto (where bfloat16 products are native, as the\n"
                  "'bf16 products' line says), on (also emulated: ~22x float32's time), off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print one JSON object");
  cmd->callback([=] {
    if (!(options->seconds > 0 && options->seconds <= 3600) || options->repeats <= 0 ||
        options->repeats > 1000) {
      throw Error("--seconds must be in (0, 3600] and --repeats in [1, 1000], got " +
                  std::to_string(options->seconds) + " and " + std::to_string(options->repeats));
    }
    Json out;
    if (*what != "update") out["env"] = bench::BenchEnv(*options);
    if (*what != "env") out["update"] = bench::BenchUpdate(*options);
    if (*json) {
      std::cout << (*what == "all" ? out : out.begin().value()).dump(2) << std::endl;
      return;
    }
    if (out.contains("env")) PrintEnvTable(out["env"]);
    if (out.contains("update")) PrintUpdateTable(out["update"]);
  });
}

}  // namespace cfgail::app
