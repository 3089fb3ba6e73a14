// Independent jobs on worker threads: the batch runs, the compare runs and the benchmark problems
// all take the next job in turn, one thread each with its own workspaces.
#pragma once

#include <functional>

namespace cosmos {

/// Runs job(k) for every k in [0, count) on `workers` threads (the calling one among them), each
/// taking the next k in turn. progress(done, count), when given, is called after each job under a
/// lock shared by the workers. The first exception thrown by a job stops the threads taking new
/// jobs and is rethrown here once every thread has finished.
void parallelFor(int count, int workers, const std::function<void(int job)>& job,
                 const std::function<void(int done, int total)>& progress = {});

}  // namespace cosmos
