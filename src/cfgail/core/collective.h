// Collective: the operations data-parallel training needs across the ranks (processes) of one run:
// sums, broadcasts from rank 0 and a gather to rank 0. Every call is collective: every rank makes
// it, in the same order, with the same sizes. The modules take a Collective* (null: one process,
// and they compute exactly what they compute alone); run/mpi_world.h implements it over MPI.
#pragma once

#include <string>
#include <vector>

namespace cfgail {

class Collective {
 public:
  virtual ~Collective() = default;

  virtual int Rank() const = 0;
  virtual int Size() const = 0;

  // values[n] <- their element-wise sum over the ranks, the same bits on every rank
  virtual void Sum(double* values, long n) = 0;
  virtual void Sum(float* values, long n) = 0;
  // values[n] <- rank 0's values[n]
  virtual void Broadcast(float* values, long n) = 0;
  virtual void Broadcast(std::string& text) = 0;
  // rank 0 gets every rank's text, by rank; the other ranks get an empty list
  virtual std::vector<std::string> Gather(const std::string& text) = 0;
};

// Rank and size of `world`, 0 and 1 without one.
inline int RankOf(const Collective* world) { return world ? world->Rank() : 0; }
inline int SizeOf(const Collective* world) { return world ? world->Size() : 1; }

}  // namespace cfgail
