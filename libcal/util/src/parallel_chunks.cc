#include "robocal/parallel_chunks.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace robocal {

size_t NumChunks(size_t n, int num_threads) {
  return std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(std::max(1, num_threads)), n));
}

void RunInChunks(size_t n, int num_threads, const std::function<void(size_t, size_t)>& work) {
  const size_t chunks = NumChunks(n, num_threads);
  std::vector<std::exception_ptr> errors(chunks);
  std::vector<std::thread> threads;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t begin = n * c / chunks, end = n * (c + 1) / chunks;
    auto run = [&work, &errors, c, begin, end] {
      try {
        work(begin, end);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    };
    if (c + 1 == chunks) {
      run();
    } else {
      threads.emplace_back(run);
    }
  }
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace robocal
