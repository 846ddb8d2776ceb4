#include "mop/features/extraction.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <thread>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::features {

void ExtractionOptions::validate() const {
  requireField(threads >= 0 && threads <= 256, "ExtractionOptions.threads", threads,
               "must be in [0, 256]");
}

FeatureFileHeader featureHeader(const std::string& dataset,
                                const std::vector<DescriptorInstance>& descriptors) {
  FeatureFileHeader h;
  h.dataset = dataset;
  for (const auto& d : descriptors)
    h.columns.push_back({d.name, d.modality, d.isBagOfWords(), d.dim(), d.options});
  return h;
}

std::vector<cv::Mat> computeDescriptors(const ObjectView& view,
                                        const std::vector<DescriptorInstance>& descriptors,
                                        std::vector<double>* ms) {
  std::vector<cv::Mat> values;
  values.reserve(descriptors.size());
  if (ms) ms->clear();
  for (const auto& d : descriptors) {
    const auto t0 = std::chrono::steady_clock::now();
    if (d.local) {
      values.push_back(d.local->computeLocal(view));
    } else {
      const std::vector<float> v = d.global->compute(view);
      values.push_back(
          cv::Mat(1, static_cast<int>(v.size()), CV_32F, const_cast<float*>(v.data())).clone());
    }
    if (ms)
      ms->push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return values;
}

ExtractionResult extractFeatures(const ViewSource& source,
                                 const std::vector<DescriptorInstance>& descriptors,
                                 const std::string& dataset, const std::string& out,
                                 const ExtractionOptions& options,
                                 const ProgressOptions& progress) {
  options.validate();
  if (descriptors.empty()) throw InvalidArgument("extractFeatures: no descriptors selected");
  FeatureFileWriter writer(out, featureHeader(dataset, descriptors), options.resume);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < source.size(); ++i)
    if (!writer.has(source.id(i).key())) todo.push_back(i);
  ExtractionResult result;
  result.resumed = writer.size();
  Progress bar("features", todo.size(), progress);
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  // Views are written in index order whatever order the threads finish them in, so the file is
  // the same bytes for any thread count, and a resumed file equals an uninterrupted one.
  std::vector<std::optional<ViewFeatures>> done(todo.size());
  std::size_t next_write = 0;
  std::mutex write_mutex;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  // One view per thread at a time: keep OpenCV from running its own pool inside. The setting is
  // process-wide (with OpenCV's TBB backend it rebuilds a shared arena), so it is changed here,
  // once, before the workers start, and given back when they are done; changing it from the
  // workers concurrently crashes.
  struct OpenCvThreads {
    int before = cv::getNumThreads();
    OpenCvThreads() { cv::setNumThreads(1); }
    ~OpenCvThreads() { cv::setNumThreads(before); }
  } opencv_threads;
  auto worker = [&]() {
    while (!failed) {
      const std::size_t t = next++;
      if (t >= todo.size()) break;
      const std::size_t i = todo[t];
      ViewFeatures v = source.id(i);
      try {
        v.values = computeDescriptors(source.load(i), descriptors);
        std::lock_guard<std::mutex> lock(write_mutex);
        done[t] = std::move(v);
        for (; next_write < todo.size() && done[next_write]; ++next_write) {
          writer.append(*done[next_write]);
          done[next_write].reset();
        }
      } catch (const Error& e) {
        std::lock_guard<std::mutex> lock(write_mutex);
        if (!error)
          error =
              std::make_exception_ptr(DataError("view " + source.id(i).key() + ": " + e.what()));
        failed = true;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(write_mutex);
        if (!error)
          error = std::make_exception_ptr(Error("view " + source.id(i).key() + ": " + e.what()));
        failed = true;
      }
      bar.advance();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  bar.finish();
  result.computed = todo.size();
  result.views = writer.size();
  writer.finish();
  return result;
}

}  // namespace mop::features
