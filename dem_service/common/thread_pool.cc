#include "dem_service/common/thread_pool.h"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>

namespace mushy::dem {
namespace {

// Spins before sleeping: a step's loops follow each other within tens of microseconds, and
// waking a sleeping thread costs microseconds too. Measured on the default case to 3 % on 2
// threads: 1.60x with 200 us, 1.55x with 5 us (bench/README.md, "Threads").
constexpr auto kSpin = std::chrono::microseconds(200);

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

template <class T, class Pred>
void spin_then_wait(const std::atomic<T>& a, Pred done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int s = 0;; ++s) {
    if (done(a.load(std::memory_order_acquire))) return;
    cpu_relax();
    if ((s & 63) == 63 && std::chrono::steady_clock::now() > until) break;
  }
  for (T v = a.load(std::memory_order_acquire); !done(v); v = a.load(std::memory_order_acquire))
    a.wait(v, std::memory_order_acquire);
}

}  // namespace

unsigned ThreadPool::usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  unsigned cores = sched_getaffinity(0, sizeof set, &set) == 0
                       ? static_cast<unsigned>(CPU_COUNT(&set))
                       : std::max(1u, std::thread::hardware_concurrency());
  if (const char* cap = std::getenv("MUSHY_RUN_CORES")) {
    const long v = std::strtol(cap, nullptr, 10);
    if (v >= 1) cores = std::min(cores, static_cast<unsigned>(v));
  }
  return std::max(1u, cores);
}

ThreadPool::ThreadPool(unsigned threads) : threads_(std::max(1u, threads)), errors_(threads_) {
  workers_.reserve(threads_ - 1);
  for (unsigned t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

unsigned ThreadPool::chunks(std::size_t n, std::size_t grain) const {
  const std::size_t by_size = n / std::max<std::size_t>(1, grain);
  return static_cast<unsigned>(std::clamp<std::size_t>(by_size, 1, threads_));
}

void ThreadPool::do_chunk(unsigned t) {
  try {
    body_(context_, chunk_begin(n_, use_, t), chunk_begin(n_, use_, t + 1), t);
  } catch (...) {
    errors_[t] = std::current_exception();
  }
}

void ThreadPool::run(std::size_t n, unsigned use, Body body, void* context) {
  body_ = body;
  context_ = context;
  n_ = n;
  use_ = use;
  std::fill(errors_.begin(), errors_.end(), nullptr);
  // Every worker answers every loop (those past `use` with an empty chunk), so none can miss one
  // or read the next loop's fields early.
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_acq_rel);  // publishes the loop to the workers
  generation_.notify_all();
  do_chunk(0);
  spin_then_wait(pending_, [](unsigned v) { return v == 0; });
  for (const auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

void ThreadPool::work(unsigned t) {
  unsigned seen = 0;
  for (;;) {
    spin_then_wait(generation_, [&](unsigned v) { return v != seen; });
    ++seen;  // the caller waits for every worker before it starts the next loop
    if (stop_.load(std::memory_order_acquire)) return;
    if (t < use_) do_chunk(t);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

}  // namespace mushy::dem
