#include "cfgail/train/data_parallel.h"

#include <vector>

namespace cfgail::train {

void AverageOverRanks(Metrics& metrics, Collective* world) {
  if (SizeOf(world) == 1 || metrics.empty()) return;
  // the values in key order (a map: the same order on every rank), summed, divided
  std::vector<double> values;
  for (const auto& [key, value] : metrics) values.push_back(value);
  world->Sum(values.data(), static_cast<long>(values.size()));
  size_t i = 0;
  for (auto& [key, value] : metrics) value = values[i++] / world->Size();
}

double SumOverRanks(double value, Collective* world) {
  if (SizeOf(world) > 1) world->Sum(&value, 1);
  return value;
}

}  // namespace cfgail::train
