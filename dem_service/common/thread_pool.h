#pragma once
// The DEM's worker threads: a fixed set that splits a loop over [0, n) into one contiguous
// chunk per thread, the caller taking chunk 0. Which chunk a thread gets depends only on n and
// the thread count, and every loop run through it writes per-index results only, so a step's
// result does not depend on the thread count (the engines sum the per-index results in index
// order afterwards, on one thread).
//
// Workers sleep on a futex between loops (std::atomic::wait) after a short spin, so an idle pool
// leaves the cores to the FEM in pipelined runs.
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace mushy::dem {

class ThreadPool {
 public:
  // threads ≥ 1: threads − 1 workers are started.
  explicit ThreadPool(unsigned threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return threads_; }

  // The cores this process may run on (its affinity mask), at most MUSHY_RUN_CORES when that is
  // set: `mushy sweep` and `mushy study` set it to share the machine between their runs.
  static unsigned usable_cores();

  // fn(begin, end, chunk) on each chunk of [0, n), chunk < size(); returns when every chunk is
  // done. Below `grain` indices per thread the loop runs on the caller alone as chunk 0 (a
  // wake-up costs microseconds). The first exception by chunk order is rethrown here, after
  // every chunk has ended.
  template <class Fn>
  void parallel_for(std::size_t n, std::size_t grain, Fn&& fn) {
    const unsigned use = chunks(n, grain);
    if (use <= 1) {
      fn(std::size_t{0}, n, 0u);
      return;
    }
    run(
        n, use,
        [](void* f, std::size_t b, std::size_t e, unsigned t) { (*static_cast<Fn*>(f))(b, e, t); },
        &fn);
  }

  // fn(k) for every chunk k < use (≤ size()), chunk 0 on the caller: for loops that split
  // several lists alike (chunk_begin).
  template <class Fn>
  void for_each_chunk(unsigned use, Fn&& fn) {
    if (use <= 1) {
      fn(0u);
      return;
    }
    run(
        use, use, [](void* f, std::size_t, std::size_t, unsigned t) { (*static_cast<Fn*>(f))(t); },
        &fn);
  }

  // The chunks a loop of n indices takes at `grain` indices per thread or more: 1..size().
  unsigned chunks(std::size_t n, std::size_t grain) const;

  // Chunk t of [0, n) in `use` chunks: [begin, end).
  static std::size_t chunk_begin(std::size_t n, unsigned use, unsigned t) { return n * t / use; }

 private:
  using Body = void (*)(void*, std::size_t, std::size_t, unsigned);
  void run(std::size_t n, unsigned use, Body body, void* context);
  void work(unsigned t);
  void do_chunk(unsigned t);

  unsigned threads_;
  std::vector<std::thread> workers_;
  std::vector<std::exception_ptr> errors_;
  // The loop being run: published by bumping generation_.
  Body body_ = nullptr;
  void* context_ = nullptr;
  std::size_t n_ = 0;
  unsigned use_ = 0;
  std::atomic<unsigned> generation_{0};
  std::atomic<unsigned> pending_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace mushy::dem
