#include "core/ensemble.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "core/progress.hpp"
#include "core/watchdog.hpp"

#if ROUGHGAS_MPI
#include <mpi.h>
#endif

namespace roughgas::ensemble {

namespace {

struct World {
  int rank = 0;
  int ranks = 1;
  int local_ranks = 1;  // the ranks on this process's node, itself included
};
World world;

Outcome attempt(const std::function<std::string(int)>& work, int k) {
  Outcome o;
  try {
    o.result = work(k);
  } catch (const WatchdogAlarm& e) {
    o.error = e.what();
    o.alarmed = true;
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

#if ROUGHGAS_MPI

// A realization's outcome as bytes, for its broadcast.
std::string pack(const Outcome& o) {
  Packer p;
  p.put<char>(o.alarmed);
  p.put(o.error);
  p.put(o.result);
  return p.take();
}

Outcome unpack(std::string_view bytes) {
  Unpacker u(bytes);
  Outcome o;
  o.alarmed = u.get<char>() != 0;
  o.error = u.get_string();
  o.result = u.get_string();
  return o;
}

// `bytes` of rank `owner` on every rank, in pieces that an int count holds.
std::string broadcast(std::string bytes, int owner) {
  std::uint64_t size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, owner, MPI_COMM_WORLD);
  bytes.resize(size);
  constexpr std::uint64_t kPiece = 1 << 30;
  for (std::uint64_t at = 0; at < size; at += kPiece)
    MPI_Bcast(bytes.data() + at, static_cast<int>(std::min(kPiece, size - at)), MPI_BYTE, owner, MPI_COMM_WORLD);
  return bytes;
}

#endif

}  // namespace

Session::Session([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
  if (!launched_by_mpi()) return;
#if ROUGHGAS_MPI
  // Only the main thread calls MPI; the realizations' threads never do.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world.ranks);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &world.local_ranks);
  MPI_Comm_free(&node);
  if (world.rank != 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
  }
#else
  std::fputs(
      "roughgas: started by an MPI launcher but built without MPI (CMake ROUGHGAS_MPI=OFF): this process runs the "
      "whole command alone\n",
      stderr);
#endif
}

Session::~Session() {
#if ROUGHGAS_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Finalize();
#endif
}

int rank() { return world.rank; }
int ranks() { return world.ranks; }
bool writes_outputs() { return world.rank == 0; }

int process_threads() {
  cpu_set_t set;
  const int allowed = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
  const int share = static_cast<int>(std::thread::hardware_concurrency()) / world.local_ranks;
  return std::max(1, std::min(allowed, share));
}

std::vector<Outcome> run(int count, const std::function<std::string(int)>& work, const std::string& label,
                         bool show_progress) {
  std::vector<int> mine;
  for (int k = world.rank; k < count; k += world.ranks) mine.push_back(k);
  const int own = static_cast<int>(mine.size());
  std::vector<Outcome> out(static_cast<std::size_t>(count));
  std::atomic<int> next{0}, done{0};
  auto worker = [&] {
    for (int i = next++; i < own; i = next++) {
      out[mine[i]] = attempt(work, mine[i]);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min(own, process_threads()); ++t) pool.emplace_back(worker);
  // Under mpirun the ranks' stderr reaches the terminal through a pipe, where a bar would not
  // draw (core/progress.hpp): one process shows its progress.
  Progress progress(label, count, show_progress && world.ranks == 1);
  while (done < own) {
    progress.update(done, done);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (auto& t : pool) t.join();
  progress.finish(count, count);
#if ROUGHGAS_MPI
  if (world.ranks > 1)
    for (int k = 0; k < count; ++k) {
      const int owner = k % world.ranks;
      const std::string bytes = broadcast(owner == world.rank ? pack(out[k]) : std::string(), owner);
      if (owner != world.rank) out[k] = unpack(bytes);
    }
#endif
  return out;
}

Statistics statistics(const std::vector<const std::vector<double>*>& realizations) {
  const int count = static_cast<int>(realizations.size());
  const std::size_t n = realizations.front()->size();
  for (const std::vector<double>* r : realizations)
    if (r->size() != n) throw std::invalid_argument("ensemble::statistics: realizations of unequal lengths");
  Statistics s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0, sum2 = 0;
    for (const std::vector<double>* r : realizations) {
      sum += (*r)[i];
      sum2 += (*r)[i] * (*r)[i];
    }
    s.mean[i] = sum / count;
    s.standard_error[i] =
        count > 1 ? std::sqrt(std::max(0.0, (sum2 - count * s.mean[i] * s.mean[i]) / (count - 1)) / count) : 0.0;
  }
  return s;
}

}  // namespace roughgas::ensemble
