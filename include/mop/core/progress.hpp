#pragma once
//! \file progress.hpp
//! Progress reporting for long work: a bar on a terminal, plain lines otherwise, nothing when
//! quiet. Thread-safe: workers may call advance() concurrently.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace mop {

struct ProgressOptions {
  bool quiet = false;  //!< print nothing
  std::FILE* stream = stderr;
  //! -1: detect (bar when the stream is a terminal); 0: plain lines; 1: bar.
  int bar = -1;
  double plain_interval_s = 5.0;  //!< minimum time between plain progress lines [s]
};

class Progress {
 public:
  Progress(std::string label, std::size_t total, ProgressOptions options = {});
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t n = 1);
  //! Prints the final line (called by the destructor if not called before).
  void finish();
  std::size_t done() const { return done_.load(); }
  std::size_t total() const { return total_; }

 private:
  void print(bool final);
  std::string label_;
  std::size_t total_;
  ProgressOptions options_;
  bool bar_ = false;
  bool finished_ = false;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace mop
