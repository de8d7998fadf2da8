#include "cfgail/run/mpi_world.h"

// MPI's C API only (OpenMPI's and MPICH's deprecated C++ bindings need their own library)
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include "cfgail/core/error.h"

namespace cfgail::run {
namespace {

// whether an MPI launcher started this process: OpenMPI's mpirun, or a PMI/PMIx launcher
bool Launched() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void Check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + call + " failed");
}

// MPI counts are int: a larger array goes in int-sized pieces
template <typename Call>
void InPieces(long n, Call call) {
  for (long offset = 0; offset < n; offset += INT_MAX) {
    call(offset, static_cast<int>(std::min<long>(INT_MAX, n - offset)));
  }
}

}  // namespace

// A thread that watches the collective in progress: one that has waited longer than the timeout
// ends the process (mpirun then ends every rank; a checkpoint is promoted whole or not at all, so
// the run resumes from the last one). The collectives themselves stay MPI's blocking calls, so
// that a run computes the same bits with and without the watch.
class MpiWorld::Watchdog {
 public:
  Watchdog(double timeout_s, int rank) : timeout_s_(timeout_s), rank_(rank) {
    thread_ = std::thread([this] { Watch(); });
  }
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> hold(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  void SetHint(const std::string& hint) {
    std::lock_guard<std::mutex> hold(mutex_);
    hint_ = hint;
  }
  // marks the start and end of a collective
  void Enter(const char* call) {
    std::lock_guard<std::mutex> hold(mutex_);
    call_ = call;
    since_ = Clock::now();
  }
  void Leave() {
    std::lock_guard<std::mutex> hold(mutex_);
    call_ = nullptr;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void Watch() {
    const auto period = std::chrono::duration<double>(std::min(1.0, timeout_s_ / 4));
    std::unique_lock<std::mutex> hold(mutex_);
    while (!wake_.wait_for(hold, period, [this] { return stop_; })) {
      if (call_ == nullptr) continue;
      const double waited = std::chrono::duration<double>(Clock::now() - since_).count();
      if (waited <= timeout_s_) continue;
      std::fprintf(stderr,
                   "cfgail: error: rank %d waited %.0f s in %s for the other ranks (--mpi-timeout "
                   "%g): a rank has stopped, hung or died, so every rank ends now; %s continues "
                   "the run from its last checkpoint\n",
                   rank_, waited, call_, timeout_s_,
                   hint_.empty() ? "cfgail train --resume RUN" : hint_.c_str());
      std::fflush(stderr);
      _exit(1);
    }
  }
  const double timeout_s_;
  const int rank_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  const char* call_ = nullptr;
  Clock::time_point since_;
  std::string hint_;
  std::thread thread_;
};

namespace {

// the watch over one collective call, for its scope (no watchdog: nothing)
class Watched {
 public:
  Watched(std::unique_ptr<MpiWorld::Watchdog>& dog, const char* call) : dog_(dog.get()) {
    if (dog_) dog_->Enter(call);
  }
  ~Watched() {
    if (dog_) dog_->Leave();
  }

 private:
  MpiWorld::Watchdog* dog_;
};

}  // namespace

std::unique_ptr<MpiWorld> MpiWorld::JoinIfLaunched(double timeout_s) {
  if (!Launched()) return nullptr;
  return std::unique_ptr<MpiWorld>(new MpiWorld(timeout_s));
}

MpiWorld::MpiWorld(double timeout_s) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) Check(MPI_Init(nullptr, nullptr), "MPI_Init");
  // errors come back as codes (and become Errors) instead of aborting the job silently
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ > 1 && timeout_s > 0) watchdog_ = std::make_unique<Watchdog>(timeout_s, rank_);
}

MpiWorld::~MpiWorld() {
  watchdog_.reset();
  // a failing rank exits without MPI_Finalize (which would wait for the others): mpirun then
  // stops the whole job on its non-zero exit
  if (std::uncaught_exceptions() == 0) MPI_Finalize();
}

void MpiWorld::SetResumeHint(const std::string& hint) {
  if (watchdog_) watchdog_->SetHint(hint);
}

void MpiWorld::Sum(double* values, long n) {
  const Watched watch(watchdog_, "MPI_Allreduce");
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Allreduce(MPI_IN_PLACE, values + offset, count, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  });
}

void MpiWorld::Sum(float* values, long n) {
  const Watched watch(watchdog_, "MPI_Allreduce");
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Allreduce(MPI_IN_PLACE, values + offset, count, MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  });
}

void MpiWorld::Broadcast(float* values, long n) {
  const Watched watch(watchdog_, "MPI_Bcast");
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Bcast(values + offset, count, MPI_FLOAT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  });
}

void MpiWorld::Broadcast(std::string& text) {
  const Watched watch(watchdog_, "MPI_Bcast");
  long size = static_cast<long>(text.size());
  Check(MPI_Bcast(&size, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  text.resize(size);
  InPieces(size, [&text](long offset, int count) {
    Check(MPI_Bcast(text.data() + offset, count, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  });
}

std::vector<std::string> MpiWorld::Gather(const std::string& text) {
  const Watched watch(watchdog_, "MPI_Gather");
  // the lengths, then the bytes (texts here are short: reports of a few hundred bytes)
  int length = static_cast<int>(text.size());
  std::vector<int> lengths(rank_ == 0 ? size_ : 0), offsets(lengths.size());
  Check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
        "MPI_Gather");
  std::string all;
  for (size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = static_cast<int>(all.size());
    all.resize(all.size() + lengths[r]);
  }
  Check(MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(),
                    MPI_CHAR, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<std::string> texts;
  for (size_t r = 0; r < lengths.size(); ++r) texts.push_back(all.substr(offsets[r], lengths[r]));
  return texts;
}

}  // namespace cfgail::run
