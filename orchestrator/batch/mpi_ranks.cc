#include "orchestrator/batch/mpi_ranks.h"

// The C API only: Open MPI's deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace mushy::batch::mpi {
namespace {

namespace fs = std::filesystem;

enum Tag : int { kJob = 1, kResult = 2, kStop = 3, kError = 4 };

bool initialised = false;
int my_rank = 0;
int world_size = 1;
std::vector<std::size_t> slots;

// A message: its fields, each as its length, ':' and its bytes.
std::string pack(const std::vector<std::string>& fields) {
  std::string s;
  for (const auto& f : fields) s += std::to_string(f.size()) + ":" + f;
  return s;
}

std::vector<std::string> unpack(const std::string& s) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (at < s.size()) {
    const std::size_t colon = s.find(':', at);
    if (colon == std::string::npos) throw std::runtime_error("a malformed message between ranks");
    const std::size_t n = std::stoul(s.substr(at, colon - at));
    fields.push_back(s.substr(colon + 1, n));
    at = colon + 1 + n;
  }
  return fields;
}

void send(int to, Tag tag, const std::string& body) {
  MPI_Send(body.data(), static_cast<int>(body.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// The message `probed` announced.
std::string receive(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_CHAR, &n);
  std::string body(static_cast<std::size_t>(n), '\0');
  MPI_Status st;
  MPI_Recv(body.data(), n, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, &st);
  return body;
}

// Exactly, and as text (hex floats).
std::string exact(double x) {
  std::ostringstream s;
  s << std::hexfloat << x;
  return s.str();
}

std::string pack_result(const LocalFinish& f) {
  const PoolResult& r = f.result;
  return pack({std::to_string(f.id), r.status, std::to_string(r.exit_code), exact(r.cpu_time),
               exact(r.wall_time), r.resumed ? "1" : "0"});
}

LocalFinish unpack_result(const std::string& body) {
  const auto v = unpack(body);
  if (v.size() != 6) throw std::runtime_error("a malformed result from a rank");
  LocalFinish f;
  f.id = std::stoul(v[0]);
  f.result.status = v[1];
  f.result.exit_code = std::stoi(v[2]);
  f.result.cpu_time = std::strtod(v[3].c_str(), nullptr);
  f.result.wall_time = std::strtod(v[4].c_str(), nullptr);
  f.result.resumed = v[5] == "1";
  return f;
}

std::size_t own_slots(MPI_Comm node) {
  int on_node = 1;
  MPI_Comm_size(node, &on_node);
  cpu_set_t set;
  CPU_ZERO(&set);
  const std::size_t bound =
      sched_getaffinity(0, sizeof set, &set) == 0 ? static_cast<std::size_t>(CPU_COUNT(&set)) : 1;
  const std::size_t share = std::max(1u, std::thread::hardware_concurrency()) /
                            static_cast<std::size_t>(std::max(1, on_node));
  return std::max<std::size_t>(1, std::min(bound, share));
}

}  // namespace

bool launched() {
  // mpirun (Open MPI), a PMIx launcher (srun --mpi=pmix, Open MPI 5), PMI-2 (srun --mpi=pmi2,
  // MPICH's hydra).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

void init(int& argc, char**& argv) {
  if (initialised) return;
  if (MPI_Init(&argc, &argv) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &my_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  const unsigned long mine = own_slots(node);
  MPI_Comm_free(&node);
  std::vector<unsigned long> all(static_cast<std::size_t>(world_size));
  MPI_Allgather(&mine, 1, MPI_UNSIGNED_LONG, all.data(), 1, MPI_UNSIGNED_LONG, MPI_COMM_WORLD);
  slots.assign(all.begin(), all.end());
}

bool active() {
  return initialised;
}
int rank() {
  return my_rank;
}
int size() {
  return world_size;
}
const std::vector<std::size_t>& default_slots() {
  return slots;
}

int serve() {
  int code = 0;
  {
    LocalRuns runs({}, slots.empty() ? 0 : slots[static_cast<std::size_t>(my_rank)]);
    const std::string where = "rank " + std::to_string(my_rank);
    try {
      for (;;) {
        bool busy = false;
        while (auto f = runs.reap(false)) {
          send(0, kResult, pack_result(*f));
          busy = true;
        }
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
          const std::string body = receive(st);
          if (st.MPI_TAG == kStop) break;
          const auto v = unpack(body);
          if (v.size() < 5) throw std::runtime_error("a malformed job from rank 0");
          PoolJob job{v[2], v[3], v[4], {v.begin() + 5, v.end()}};
          const std::size_t id = std::stoul(v[0]);
          try {
            runs.start(id, job, v[1]);
          } catch (const std::exception& e) {
            // That job failed here; the others go on.
            LocalFinish f{id, {}};
            f.result.status = "failed: " + where + " could not start it: " + e.what();
            send(0, kResult, pack_result(f));
          }
          busy = true;
        }
        if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    } catch (const std::exception& e) {
      // Rank 0 turns this into an error of the whole command rather than waiting for ever.
      send(0, kError, where + ": " + e.what());
      code = 1;
      // Wait for rank 0 to stop (or abort) everything.
      MPI_Status st;
      for (;;) {
        MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        receive(st);
        if (st.MPI_TAG == kStop) break;
      }
    }
  }  // runs still going are killed here (only when rank 0 stopped early)
  MPI_Finalize();
  return code;
}

void finish() {
  for (int r = 1; r < world_size; ++r) send(r, kStop, "");
  MPI_Finalize();
}

void abort_all(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

void send_job(int to, std::size_t id, const PoolJob& job, const fs::path& mushy) {
  std::vector<std::string> v = {std::to_string(id), mushy.string(), job.label, job.folder.string(),
                                job.case_file.string()};
  v.insert(v.end(), job.sets.begin(), job.sets.end());
  send(to, kJob, pack(v));
}

std::optional<LocalFinish> poll_result(int& from) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return std::nullopt;
  const std::string body = receive(st);
  from = st.MPI_SOURCE;
  if (st.MPI_TAG == kError) throw std::runtime_error(body);
  if (st.MPI_TAG != kResult)
    throw std::runtime_error("an unexpected message from rank " + std::to_string(from));
  return unpack_result(body);
}

}  // namespace mushy::batch::mpi
