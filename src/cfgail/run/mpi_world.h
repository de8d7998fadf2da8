// run: the Collective (core/collective.h) over MPI, for `mpirun -np N cfgail train`: one MPI
// session per process, joined only when mpirun (or another MPI launcher) started the process, so
// that a plain `cfgail train` never initialises MPI.
#pragma once

#include <memory>
#include <string>

#include "cfgail/core/collective.h"

namespace cfgail::run {

class MpiWorld : public Collective {
 public:
  // MPI_Init when an MPI launcher started this process (its environment says so), else null.
  // With several ranks and timeout_s > 0, a rank that waits longer than timeout_s in one
  // collective (another rank stopped, hung or gone) ends its process with one line naming the
  // call, and mpirun ends the others: the run resumes from its last complete checkpoint.
  static std::unique_ptr<MpiWorld> JoinIfLaunched(double timeout_s = 0);
  ~MpiWorld() override;  // MPI_Finalize, unless an exception is unwinding (the job is aborting)

  // The command that continues the run, for the timeout's message (e.g. "cfgail train --resume R").
  void SetResumeHint(const std::string& hint);

  class Watchdog;  // the timeout's watch (mpi_world.cc)

  // The world to train over: this one with several ranks, null with one (mpirun -np 1 computes
  // exactly what a plain process computes).
  Collective* ForTraining() { return size_ > 1 ? this : nullptr; }

  int Rank() const override { return rank_; }
  int Size() const override { return size_; }
  void Sum(double* values, long n) override;
  void Sum(float* values, long n) override;
  void Broadcast(float* values, long n) override;
  void Broadcast(std::string& text) override;
  std::vector<std::string> Gather(const std::string& text) override;

 private:
  explicit MpiWorld(double timeout_s);
  int rank_ = 0, size_ = 1;
  std::unique_ptr<Watchdog> watchdog_;  // null without a timeout
};

}  // namespace cfgail::run
