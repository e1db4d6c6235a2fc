// The step's loops on several threads: the pool covers every index once and passes on a
// chunk's failure; a run gives bit for bit the same grains and counters on 1, 2 or 3 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "dem_service/common/thread_pool.h"
#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::box;

TEST(ThreadPool, EveryIndexOnceInContiguousChunksOfItsThreads) {
  for (unsigned threads : {1u, 2u, 3u, 4u}) {
    ThreadPool pool(threads);
    for (std::size_t n : {0u, 1u, 5u, 7u, 1000u, 100003u}) {
      std::vector<int> seen(n, 0);
      std::vector<unsigned> chunk_of(n, 99);
      pool.parallel_for(n, 1, [&](std::size_t b, std::size_t e, unsigned c) {
        for (std::size_t i = b; i < e; ++i) {
          ++seen[i];
          chunk_of[i] = c;
        }
      });
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(seen[i], 1) << "index " << i << " of " << n << ", " << threads << " threads";
        ASSERT_LT(chunk_of[i], threads);
        if (i > 0) {
          ASSERT_GE(chunk_of[i], chunk_of[i - 1]);  // contiguous, in chunk order
        }
      }
    }
  }
}

TEST(ThreadPool, BelowTheGrainTheCallerRunsTheLoopAlone) {
  ThreadPool pool(3);
  const auto caller = std::this_thread::get_id();
  int calls = 0;
  pool.parallel_for(100, 64, [&](std::size_t b, std::size_t e, unsigned c) {
    ++calls;
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(c, 0u);
    EXPECT_EQ(b, 0u);
    EXPECT_EQ(e, 100u);
  });
  EXPECT_EQ(calls, 1);
  // 2 × 64 indices: two chunks, one on a worker.
  std::atomic<int> off_caller{0};
  pool.parallel_for(128, 64, [&](std::size_t, std::size_t, unsigned c) {
    if (std::this_thread::get_id() != caller) ++off_caller;
    EXPECT_LT(c, 2u);
  });
  EXPECT_EQ(off_caller.load(), 1);
}

TEST(ThreadPool, AChunksFailureIsRethrownAfterEveryChunkEnded) {
  ThreadPool pool(3);
  std::atomic<int> finished{0};
  try {
    pool.parallel_for(300, 1, [&](std::size_t b, std::size_t, unsigned c) {
      if (c == 1) throw std::runtime_error("chunk 1 failed at " + std::to_string(b));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk 1 failed at 100");
  }
  EXPECT_EQ(finished.load(), 2);
  // The pool goes on working after a failure.
  std::atomic<std::size_t> sum{0};
  pool.parallel_for(300, 1, [&](std::size_t b, std::size_t e, unsigned) { sum += e - b; });
  EXPECT_EQ(sum.load(), 300u);
}

TEST(ThreadPool, ManyShortLoopsInARowLoseNone) {
  ThreadPool pool(3);
  std::vector<double> v(600);
  for (int round = 0; round < 20000; ++round)
    pool.parallel_for(v.size(), 1, [&](std::size_t b, std::size_t e, unsigned) {
      for (std::size_t i = b; i < e; ++i) v[i] += 1.0;
    });
  for (double x : v) ASSERT_EQ(x, 20000.0);
}

TEST(ThreadPool, UsableCoresFollowTheAffinityAndTheRunsShare) {
  const unsigned all = ThreadPool::usable_cores();
  EXPECT_GE(all, 1u);
  EXPECT_LE(all, std::max(1u, std::thread::hardware_concurrency()));
  setenv("MUSHY_RUN_CORES", "1", 1);
  EXPECT_EQ(ThreadPool::usable_cores(), 1u);
  setenv("MUSHY_RUN_CORES", "1000", 1);
  EXPECT_EQ(ThreadPool::usable_cores(), all);
  unsetenv("MUSHY_RUN_CORES");
}

// 300 ellipses (1200 discs) at ψ = 0.8 with drag relative to the cavity's liquid, packed and
// squeezed by two increments: enough listed ellipse pairs (over 64 per thread) and grains (over
// 64 per thread for the drag) that those loops are split (disc pairs stay on one thread).
struct ThreadedRun {
  Particles grains;
  std::vector<IncrementStats> stats;
  PackingResult packing;
  unsigned threads = 0;
};

ThreadedRun threaded_run(std::uint32_t threads, GrainShape shape) {
  EngineParams p = testing::thesis_params();
  p.shape = shape;
  if (shape == GrainShape::kDisc) p.aspect_ratio = 1.0;
  p.count = shape == GrainShape::kDisc ? 1200 : 300;
  p.solid_fraction = 0.8;
  p.safety = 0.3;
  p.laws.normal_damping_ratio = p.laws.tangential_damping_ratio = 0.3;
  p.liquid = LiquidKind::kDrag;
  p.liquid_follows_cavity = true;
  p.packing_stages = 4;
  p.threads = threads;
  Engine e(p);
  ThreadedRun r;
  r.threads = e.threads();
  const double side = shape == GrainShape::kDisc ? 8e-3 : 4e-3;
  r.packing = e.pack(box(side, side));
  for (double f : {0.975, 0.95}) r.stats.push_back(e.advance(box(side / f, side * f), 5e-3));
  r.grains = e.particles();
  return r;
}

void expect_identical(const ThreadedRun& a, const ThreadedRun& b) {
  EXPECT_EQ(a.packing.steps, b.packing.steps);
  EXPECT_EQ(a.packing.max_overlap, b.packing.max_overlap);
  auto fa = const_cast<Particles&>(a.grains).fields();
  auto fb = const_cast<Particles&>(b.grains).fields();
  for (std::size_t k = 0; k < fa.size(); ++k)
    EXPECT_EQ(*fa[k], *fb[k]) << "field " << k << ", " << a.threads << " vs " << b.threads
                              << " threads";
  ASSERT_EQ(a.stats.size(), b.stats.size());
  for (std::size_t k = 0; k < a.stats.size(); ++k) {
    EXPECT_EQ(a.stats[k].steps, b.stats[k].steps);
    EXPECT_EQ(a.stats[k].max_overlap, b.stats[k].max_overlap);
    EXPECT_EQ(a.stats[k].dissipated, b.stats[k].dissipated);
    EXPECT_EQ(a.stats[k].mean_wall_force, b.stats[k].mean_wall_force);
    EXPECT_EQ(a.stats[k].segment_force, b.stats[k].segment_force);
    EXPECT_EQ(a.stats[k].geometry.evaluations, b.stats[k].geometry.evaluations);
    EXPECT_EQ(a.stats[k].geometry.failures, b.stats[k].geometry.failures);
    EXPECT_EQ(a.stats[k].drag_guard_hits, b.stats[k].drag_guard_hits);
  }
}

TEST(EngineThreads, EllipsesGiveTheSameRunBitForBitOnOneTwoOrThreeThreads) {
  const ThreadedRun one = threaded_run(1, GrainShape::kEllipse);
  ASSERT_EQ(one.threads, 1u);
  EXPECT_GT(one.stats.back().steps, 0u);
  EXPECT_GT(one.stats.back().mean_wall_force, 0.0);  // the walls press: their loop ran
  for (std::uint32_t t : {2u, 3u}) {
    const ThreadedRun many = threaded_run(t, GrainShape::kEllipse);
    ASSERT_EQ(many.threads, t);
    expect_identical(one, many);
  }
}

TEST(EngineThreads, DiscsGiveTheSameRunBitForBitOnOneOrTwoThreads) {
  expect_identical(threaded_run(1, GrainShape::kDisc), threaded_run(2, GrainShape::kDisc));
}

TEST(EngineThreads, ZeroMeansTheUsableCores) {
  EngineParams p = testing::thesis_params();
  p.threads = 0;
  EXPECT_EQ(Engine(p).threads(), ThreadPool::usable_cores());
}

}  // namespace
}  // namespace mushy::dem
