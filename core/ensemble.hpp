#pragma once
// The ensemble runner: realizations k = 0..R-1 of one piece of work, run on this process's
// threads and, where an MPI launcher (mpirun, srun) started roughgas, spread over its ranks,
// every rank handed every realization's result in realization order. Each realization is
// computed by one rank alone and travels as bytes, so what a rank gets does not depend on the
// number of ranks or threads, and every rank goes on through the same code with the same
// numbers: `compare`, `fit` and `ensemble` run unchanged under mpirun and only rank 0 writes
// and prints.
//
// In core/ rather than beside the models: the work is a callback, so the runner needs nothing
// above core/, and core/files (write_file) asks it which process writes.
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace roughgas::ensemble {

// MPI for the life of main(). Joins MPI where a launcher started the process (its variables
// OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE are set) and roughgas was built with MPI; else
// the process is rank 0 of 1 and MPI is never initialized (a launcher's process of a build
// without MPI says so on stderr). Ranks other than 0 send stdout and stderr to /dev/null: they
// compute what rank 0 prints.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

int rank();   // 0 outside MPI
int ranks();  // 1 outside MPI
// Only rank 0 writes files and prints.
bool writes_outputs();

// The threads this process gives realizations: the cores it may run on (its affinity mask),
// and no more than its share of the machine's cores among the ranks on the same node.
int process_threads();

// What one realization gave: its result, or the message of what it threw (`alarmed`: a watchdog
// stopped it, core/watchdog.hpp).
struct Outcome {
  std::string result;
  std::string error;
  bool alarmed = false;
};

// Runs work(k) for k = 0..count-1: rank r the k with k mod ranks() == r, on process_threads()
// threads taking the next k as they come free; then every rank receives every outcome,
// broadcast by its rank in the order of k. All ranks must call it alike (the same count, in
// the same sequence of calls). A process without other ranks shows its progress (core/progress.hpp).
std::vector<Outcome> run(int count, const std::function<std::string(int k)>& work, const std::string& label,
                         bool show_progress);

// The mean over realizations (in the order given) of each element and the standard error of
// that mean, s/sqrt(R) with s the sample standard deviation (zero for one realization).
struct Statistics {
  std::vector<double> mean, standard_error;
};
Statistics statistics(const std::vector<const std::vector<double>*>& realizations);

// A realization's result as bytes: scalars and vectors of trivially copyable types, copied bit
// for bit, read back in the order written.
class Packer {
 public:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put(const T& x) { bytes_.append(reinterpret_cast<const char*>(&x), sizeof x); }
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  requires std::is_trivially_copyable_v<T> T get() {
    T x;
    std::memcpy(&x, take(1, sizeof x), sizeof x);
    return x;
  }
  template <class T>
  requires std::is_trivially_copyable_v<T> std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    const char* p = take(n, sizeof(T));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), p, n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    return std::string(take(n, 1), n);
  }
  bool done() const { return bytes_.empty(); }

 private:
  // The next n items of `size` bytes.
  const char* take(std::uint64_t n, std::size_t size) {
    if (n > bytes_.size() / size) throw std::logic_error("ensemble::Unpacker: read past the end of the bytes");
    const char* p = bytes_.data();
    bytes_.remove_prefix(n * size);
    return p;
  }
  std::string_view bytes_;
};

}  // namespace roughgas::ensemble
