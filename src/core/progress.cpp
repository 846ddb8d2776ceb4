#include "mop/core/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace mop {

Progress::Progress(std::string label, std::size_t total, ProgressOptions options)
    : label_(std::move(label)), total_(total), options_(options) {
  bar_ = options_.bar == 1 ||
         (options_.bar == -1 && options_.stream && isatty(fileno(options_.stream)));
  start_ = last_print_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t n) {
  done_ += n;
  if (options_.quiet || !options_.stream) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if ((bar_ && since > 0.1) || (!bar_ && since >= options_.plain_interval_s)) {
    last_print_ = now;
    print(false);
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!options_.quiet && options_.stream) print(true);
}

void Progress::print(bool final) {
  const std::size_t d = std::min(done_.load(), total_);
  const double frac = total_ ? static_cast<double>(d) / total_ : 1.0;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (bar_) {
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(options_.stream, "\r%s [%s] %zu/%zu %.1fs%s", label_.c_str(), bar.c_str(), d,
                 total_, elapsed, final ? "\n" : "");
  } else {
    std::fprintf(options_.stream, "%s: %zu/%zu (%.0f%%) %.1fs%s\n", label_.c_str(), d, total_,
                 100.0 * frac, elapsed, final ? " done" : "");
  }
  std::fflush(options_.stream);
}

}  // namespace mop
