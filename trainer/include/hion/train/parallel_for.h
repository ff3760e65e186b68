// Hion trainer — work items handed out to a few threads.
#ifndef HION_TRAIN_PARALLEL_FOR_H_
#define HION_TRAIN_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace hion::train {

/// Runs work(i) for every i in [0, count) on at most `threads` threads, the caller's among them;
/// each i runs once, on one thread. Which thread runs which i varies: for results that do not
/// depend on the thread count, work(i) must write only its own part of the output.
template <class F>
void ParallelFor(int count, int threads, const F& work) {
  std::atomic<int> next{0};
  auto run = [&] {
    for (int i; (i = next.fetch_add(1)) < count;) work(i);
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < std::min(threads, count); ++t) workers.emplace_back(run);
  run();
  for (std::thread& w : workers) w.join();
}

}  // namespace hion::train

#endif  // HION_TRAIN_PARALLEL_FOR_H_
