#include "cfgail/train/mpi_world.h"

// MPI's C API only (OpenMPI's and MPICH's deprecated C++ bindings need their own library)
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <exception>

#include "cfgail/core/error.h"

namespace cfgail::train {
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

std::unique_ptr<MpiWorld> MpiWorld::JoinIfLaunched() {
  if (!Launched()) return nullptr;
  return std::unique_ptr<MpiWorld>(new MpiWorld());
}

MpiWorld::MpiWorld() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) Check(MPI_Init(nullptr, nullptr), "MPI_Init");
  // errors come back as codes (and become Errors) instead of aborting the job silently
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  // a failing rank exits without MPI_Finalize (which would wait for the others): mpirun then
  // stops the whole job on its non-zero exit
  if (std::uncaught_exceptions() == 0) MPI_Finalize();
}

void MpiWorld::Sum(double* values, long n) {
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Allreduce(MPI_IN_PLACE, values + offset, count, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  });
}

void MpiWorld::Sum(float* values, long n) {
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Allreduce(MPI_IN_PLACE, values + offset, count, MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  });
}

void MpiWorld::Broadcast(float* values, long n) {
  InPieces(n, [values](long offset, int count) {
    Check(MPI_Bcast(values + offset, count, MPI_FLOAT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  });
}

void MpiWorld::Broadcast(std::string& text) {
  long size = static_cast<long>(text.size());
  Check(MPI_Bcast(&size, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  text.resize(size);
  InPieces(size, [&text](long offset, int count) {
    Check(MPI_Bcast(text.data() + offset, count, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  });
}

std::vector<std::string> MpiWorld::Gather(const std::string& text) {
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

}  // namespace cfgail::train
