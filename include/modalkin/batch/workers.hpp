#pragma once
// Workers: a fixed set of threads for the batch functions (batch/batch.hpp). The threads start once, when
// the object is built (that allocates); each run() afterwards hands out [0, count) in chunks whose
// boundaries are multiples of `grain` (first come, first served: rows that cost more, such as IK
// targets that need restarts, do not hold up the others), joins in on the caller's thread, and
// returns when all are done: no allocation, no exception. Calls from several threads on one Workers
// are taken one at a time.
//
// The split does not change a result: every batch function computes each row the same way whatever
// block or thread it falls in, so a threaded call is bit-identical to a single-threaded one (tested).

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace modalkin {

class Workers {
 public:
  // threads: how many threads share a run (the caller's included); 0 means one per hardware thread.
  explicit Workers(unsigned threads = 0) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    helpers_.reserve(threads - 1);
    try {
      for (unsigned i = 1; i < threads; ++i) helpers_.emplace_back([this] { serve(); });
    } catch (...) {  // the system refused a thread: stop the ones started, then report it
      stop();
      throw;
    }
  }
  ~Workers() { stop(); }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  unsigned size() const noexcept { return static_cast<unsigned>(helpers_.size()) + 1; }

  // task(begin, end) over the parts of [0, count); task must not throw.
  template <class Task>
  void run(std::size_t count, std::size_t grain, Task& task) noexcept {
    std::lock_guard<std::mutex> one_run_at_a_time(run_);
    if (grain == 0) grain = 1;
    // About 64 chunks per thread: enough to even out unequal rows, few enough to cost nothing.
    const std::size_t grains = (count + grain - 1) / grain;
    const std::size_t per_chunk = std::max<std::size_t>(1, grains / (64 * size()));
    Job job{count,
            per_chunk * grain,
            &task,
            [](void* t, std::size_t b, std::size_t e) { (*static_cast<Task*>(t))(b, e); },
            {0}};
    if (size() == 1 || grains <= 1) {
      job.work();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(state_);
      job_ = &job;
      pending_ = size() - 1;
      ++generation_;
    }
    wake_.notify_all();
    job.work();
    std::unique_lock<std::mutex> lock(state_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  struct Job {
    std::size_t count, chunk;
    void* task;
    void (*call)(void*, std::size_t, std::size_t);
    std::atomic<std::size_t> next;

    void work() noexcept {
      for (;;) {
        const std::size_t begin = next.fetch_add(chunk, std::memory_order_relaxed);
        if (begin >= count) return;
        call(task, begin, std::min(count, begin + chunk));
      }
    }
  };

  void stop() noexcept {
    {
      std::lock_guard<std::mutex> lock(state_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
    helpers_.clear();
  }

  void serve() {
    unsigned long long seen = 0;
    for (;;) {
      Job* job;
      {
        std::unique_lock<std::mutex> lock(state_);
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        job = job_;
      }
      job->work();
      {
        std::lock_guard<std::mutex> lock(state_);
        --pending_;
      }
      done_.notify_one();
    }
  }

  std::vector<std::thread> helpers_;
  std::mutex run_;    // one run at a time
  std::mutex state_;  // guards what follows
  std::condition_variable wake_, done_;
  Job* job_ = nullptr;
  unsigned pending_ = 0;
  unsigned long long generation_ = 0;
  bool stopping_ = false;
};

}  // namespace modalkin
