#include "dunes/base/parallel.hpp"

#include <atomic>
#include <memory>
#include <thread>

namespace dunes {

namespace {

thread_local std::size_t this_worker = 0;
thread_local bool inside_loop = false;
std::atomic<int> worker_count{1};

void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until done(value of a) holds: a short spin (about 20-50 microseconds, so that the next
// loop of a step, which follows within that time on idle cores, finds the worker awake), then
// a futex wait that leaves the core to whoever needs it.
template <class Done> void await(const std::atomic<unsigned>& a, Done done) {
  constexpr int spins = 2000;
  for (int i = 0; i < spins; ++i) {
    if (done(a.load(std::memory_order_acquire)))
      return;
    pause();
  }
  for (unsigned v = a.load(std::memory_order_acquire); !done(v);
       v = a.load(std::memory_order_acquire))
    a.wait(v, std::memory_order_acquire);
}

// workers - 1 threads beside the caller's; the caller is worker 0 of every loop.
class Pool {
public:
  explicit Pool(int workers) {
    try {
      for (int k = 1; k < workers; ++k)
        threads_.emplace_back([this, k] { work(static_cast<std::size_t>(k)); });
    } catch (...) { // a thread could not be made (no memory for its stack): the error, not abort
      end_threads();
      throw;
    }
  }
  ~Pool() { end_threads(); }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  void run(std::size_t count, void (*call)(const void*, std::size_t, std::size_t),
           const void* body) {
    const std::size_t workers = threads_.size() + 1;
    job_ = {count, std::min(workers, count), call, body};
    remaining_.store(static_cast<unsigned>(threads_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release); // publishes job_ and remaining_
    generation_.notify_all();
    do_share(0);
    await(remaining_, [](unsigned left) { return left == 0; });
  }

private:
  void end_threads() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& t : threads_)
      t.join();
  }

  struct Job {
    std::size_t count = 0, ranges = 0;
    void (*call)(const void*, std::size_t, std::size_t) = nullptr;
    const void* body = nullptr;
  };

  void do_share(std::size_t k) {
    if (k >= job_.ranges)
      return;
    inside_loop = true;
    job_.call(job_.body, range_start(job_.count, job_.ranges, k),
              range_start(job_.count, job_.ranges, k + 1));
    inside_loop = false;
  }

  void work(std::size_t k) {
    this_worker = k;
    unsigned seen = 0;
    for (;;) {
      await(generation_, [seen](unsigned g) { return g != seen; });
      seen = generation_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_relaxed))
        return;
      do_share(k);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1)
        remaining_.notify_one();
    }
  }

  std::vector<std::thread> threads_;
  Job job_;
  std::atomic<unsigned> generation_{0}, remaining_{0};
  std::atomic<bool> stop_{false};
};

std::unique_ptr<Pool>& pool() {
  static std::unique_ptr<Pool> p;
  return p;
}

} // namespace

int worker_threads() {
  return worker_count.load(std::memory_order_relaxed);
}

void set_worker_threads(int n) {
  n = std::max(1, n);
  if (n == worker_threads())
    return;
  pool().reset(); // its threads end before the new ones start
  if (n > 1)
    pool() = std::make_unique<Pool>(n);
  worker_count.store(n, std::memory_order_relaxed);
}

std::size_t worker_index() {
  return this_worker;
}

bool in_parallel_loop() {
  return inside_loop;
}

void detail::run_ranges(std::size_t count, void (*call)(const void*, std::size_t, std::size_t),
                        const void* body) {
  pool()->run(count, call, body);
}

} // namespace dunes
