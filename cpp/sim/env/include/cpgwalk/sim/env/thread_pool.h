// A fixed set of worker threads that run one parallel-for at a time. The caller's thread
// works too, so N threads means N - 1 workers. Each thread takes the next task index
// until none is left, so a slow task (an env in contact-rich motion) does not hold back
// a whole fixed share. Exceptions thrown by a task are rethrown in the caller (the first
// one; the remaining tasks of that call still run).
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cpgwalk::sim {

/// Most threads any one call starts (a thread pool, a batched env, a benchmark): far
/// above the cores of any machine this runs on (more threads than cores only add
/// switching), and it stops a typo from exhausting the process limit.
inline constexpr int kMaxThreads = 64;

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Runs task(i) for i in [0, n) on the pool's threads; returns when all are done.
  void parallel_for(int n, const std::function<void(int)>& task);

 private:
  void worker_loop();
  void run_tasks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* task_ = nullptr;
  int n_ = 0, pending_ = 0;
  std::atomic<int> next_{0};  // the next task index to take
  long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace cpgwalk::sim
