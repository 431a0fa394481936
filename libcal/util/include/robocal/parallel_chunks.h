// Runs work(begin, end) over [0, n) in min(num_threads, n) contiguous chunks,
// chunk c = [n c / chunks, n (c + 1) / chunks), the last on the calling
// thread. `work` runs on several threads at once and must write only to what
// belongs to its range. The first exception of a chunk (a ROBOCAL_CHECK) is
// rethrown on the calling thread after every chunk has finished.
#pragma once

#include <cstddef>
#include <functional>

namespace robocal {

void RunInChunks(size_t n, int num_threads, const std::function<void(size_t, size_t)>& work);

// The number of chunks RunInChunks uses (at least 1).
size_t NumChunks(size_t n, int num_threads);

}  // namespace robocal
