#pragma once

#include <cstddef>
#include <functional>
#include <stop_token>

namespace digihead {

/// Reports progress of a long job as (done, total) work units. Called from
/// worker threads; implementations must be thread-safe and cheap.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

/// The hook every long core job takes: progress out, cancellation in.
struct JobControl {
  ProgressFn progress;        ///< may be empty
  std::stop_token stop;       ///< a default token never requests a stop

  bool stopRequested() const { return stop.stop_requested(); }
  void report(std::size_t done, std::size_t total) const {
    if (progress) progress(done, total);
  }
};

/// Thrown by a job that noticed its stop token; outputs it finished are whole.
struct JobCancelled {};

}  // namespace digihead
