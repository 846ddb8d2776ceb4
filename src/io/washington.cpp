#include "mop/io/washington.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace fs = std::filesystem;

namespace mop::io {

std::string WashingtonFrameKey::stem() const {
  return instance + "_" + std::to_string(video) + "_" + std::to_string(frame);
}

bool WashingtonFrameKey::operator<(const WashingtonFrameKey& o) const {
  if (category != o.category) return category < o.category;
  if (instance != o.instance) return instance < o.instance;
  if (video != o.video) return video < o.video;
  return frame < o.frame;
}

namespace {

bool allDigits(const std::string& s) {
  return !s.empty() && s.size() < 9 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

//! "<instance>_<video>_<frame>_crop.png" → video, frame.
bool parseCropName(const std::string& name, const std::string& instance, int& video, int& frame) {
  const std::string suffix = "_crop.png";
  if (name.size() <= instance.size() + 1 + suffix.size() || name.rfind(instance + "_", 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const std::string mid =
      name.substr(instance.size() + 1, name.size() - instance.size() - 1 - suffix.size());
  const auto us = mid.find('_');
  if (us == std::string::npos) return false;
  const std::string v = mid.substr(0, us), f = mid.substr(us + 1);
  if (!allDigits(v) || !allDigits(f)) return false;
  video = std::stoi(v);
  frame = std::stoi(f);
  return true;
}

//! "<cat>_<n>" for category `cat`.
bool isInstanceDir(const std::string& name, const std::string& cat) {
  return name.size() > cat.size() + 1 && name.rfind(cat + "_", 0) == 0 &&
         allDigits(name.substr(cat.size() + 1));
}

std::string resolveRoot(const std::string& dir) {
  std::error_code ec;
  const fs::path nested = fs::path(dir) / "rgbd-dataset";
  if (fs::is_directory(nested, ec)) return nested.string();
  return dir;
}

struct Scan {
  std::map<std::string, std::vector<std::string>> instances;
  std::vector<WashingtonFrameKey> frames;
};

Scan scan(const std::string& root) {
  Scan s;
  std::error_code ec;
  std::vector<fs::path> cats;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory(ec)) cats.push_back(e.path());
  for (const auto& c : cats) {
    const std::string cat = c.filename().string();
    for (const auto& ie : fs::directory_iterator(c, ec)) {
      const std::string inst = ie.path().filename().string();
      if (!ie.is_directory(ec) || !isInstanceDir(inst, cat)) continue;
      std::size_t n = 0;
      for (const auto& fe : fs::directory_iterator(ie.path(), ec)) {
        int video = 0, frame = 0;
        if (parseCropName(fe.path().filename().string(), inst, video, frame)) {
          s.frames.push_back({cat, inst, video, frame});
          ++n;
        }
      }
      if (n) s.instances[cat].push_back(inst);
    }
  }
  for (auto& [c, v] : s.instances) std::sort(v.begin(), v.end());
  std::sort(s.frames.begin(), s.frames.end());
  return s;
}

}  // namespace

WashingtonDataset::WashingtonDataset(const std::string& dir) {
  requireDirectory(dir);
  root_ = resolveRoot(dir);
  Scan s = scan(root_);
  if (s.frames.empty())
    throw IoError(dir,
                  "unknown dataset layout: no Washington RGB-D frames "
                  "(<cat>/<cat>_<n>/<cat>_<n>_<video>_<frame>_crop.png) and no mop "
                  "dataset.json");
  instances_ = std::move(s.instances);
  frames_ = std::move(s.frames);
}

bool WashingtonDataset::looksLike(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  // Cheap check: one category directory with one instance directory with one crop.
  const std::string root = resolveRoot(dir);
  for (const auto& c : fs::directory_iterator(root, ec)) {
    if (!c.is_directory(ec)) continue;
    const std::string cat = c.path().filename().string();
    for (const auto& i : fs::directory_iterator(c.path(), ec)) {
      const std::string inst = i.path().filename().string();
      if (!i.is_directory(ec) || !isInstanceDir(inst, cat)) continue;
      for (const auto& f : fs::directory_iterator(i.path(), ec)) {
        int v, fr;
        if (parseCropName(f.path().filename().string(), inst, v, fr)) return true;
      }
    }
  }
  return false;
}

std::vector<std::string> WashingtonDataset::categories() const {
  std::vector<std::string> c;
  for (const auto& [k, v] : instances_) c.push_back(k);
  return c;
}

std::size_t WashingtonDataset::instanceCount() const {
  std::size_t n = 0;
  for (const auto& [k, v] : instances_) n += v.size();
  return n;
}

std::string WashingtonDataset::framePath(const WashingtonFrameKey& key,
                                         const std::string& suffix) const {
  return (fs::path(root_) / key.category / key.instance / (key.stem() + "_" + suffix)).string();
}

std::vector<WashingtonView> WashingtonDataset::turntableViews(int views, int video) const {
  requireField(views >= 1, "WashingtonDataset::turntableViews views", views, "must be >= 1");
  requireField(video >= 0, "WashingtonDataset::turntableViews video", video,
               "must be >= 0 (0 = lowest)");
  std::vector<WashingtonView> out;
  std::error_code ec;
  // frames_ is sorted by category, instance, video, frame: one run per instance.
  for (std::size_t b = 0; b < frames_.size();) {
    std::size_t e = b;
    while (e < frames_.size() && frames_[e].instance == frames_[b].instance &&
           frames_[e].category == frames_[b].category)
      ++e;
    const int v = video > 0 ? video : frames_[b].video;
    std::vector<std::size_t> masked;
    for (std::size_t i = b; i < e; ++i)
      if (frames_[i].video == v && fs::exists(framePath(frames_[i], "maskcrop.png"), ec))
        masked.push_back(i);
    const std::size_t n = masked.size(),
                      m = std::min<std::size_t>(n, static_cast<std::size_t>(views));
    for (std::size_t k = 0; k < m; ++k)
      out.push_back({frames_[masked[k * n / m]], static_cast<int>(k)});
    b = e;
  }
  return out;
}

}  // namespace mop::io
