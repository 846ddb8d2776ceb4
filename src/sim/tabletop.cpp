#include "mop/sim/tabletop.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/core/rng.hpp"
#include "mop/io/pcd.hpp"
#include "mop/sim/mesh.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::sim {

namespace {

constexpr std::int32_t kTableId = 1, kSurroundId = 2, kFirstObjectId = 10;

const std::vector<std::pair<TableTopKind, const char*>>& kindNames() {
  static const std::vector<std::pair<TableTopKind, const char*>> k = {
      {TableTopKind::Boxes, "boxes"},       {TableTopKind::Stacked, "stacked"},
      {TableTopKind::Occluded, "occluded"}, {TableTopKind::Cylinders, "cylinders"},
      {TableTopKind::Mixed, "mixed"},       {TableTopKind::Complex, "complex"}};
  return k;
}

Json rgbJson(const Eigen::Vector3d& c) { return Json::array({c.x(), c.y(), c.z()}); }

//! A saturated or neutral colour, as printed packaging and painted objects are.
Eigen::Vector3d randomColor(Rng& rng) {
  cv::Mat hsv(1, 1, CV_32FC3,
              cv::Scalar(rng.uniform(0, 360),
                         rng.bernoulli(0.2) ? rng.uniform(0, 0.15) : rng.uniform(0.4, 0.95),
                         rng.uniform(0.3, 0.95)));
  cv::Mat rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
  const cv::Vec3f c = rgb.at<cv::Vec3f>(0, 0);
  return {c[0], c[1], c[2]};
}

Json material(Rng& rng, bool printed) {
  Json m = {{"color", rgbJson(randomColor(rng))}, {"specular", rng.uniform(0.05, 0.3)}};
  if (printed) {
    Json layers = Json::array();
    layers.push_back(
        {{"type", "stripes"},
         {"colors", Json::array({rgbJson(randomColor(rng)), rgbJson(randomColor(rng))})},
         {"count", rng.uniformInt(2, 8)},
         {"angle_deg", rng.bernoulli(0.5) ? 0 : 90},
         {"rect", Json::array({0.0, rng.uniform(0.2, 0.5), 1.0, rng.uniform(0.6, 0.9)})}});
    layers.push_back({{"type", "text_blocks"},
                      {"rect", Json::array({0.1, 0.05, 0.9, 0.25})},
                      {"color", rgbJson(randomColor(rng))},
                      {"seed", rng.uniformInt(1, 1 << 30)}});
    m["color"] = rgbJson(Eigen::Vector3d(1, 1, 1));
    m["texture"] = {{"width", 128},
                    {"height", 128},
                    {"background", rgbJson(randomColor(rng))},
                    {"layers", layers}};
  }
  return m;
}

//! An OSD-like object: a box (packaging), a cylinder (can, jar), a cup or a bowl.
Json builtinObject(const std::string& shape, Rng& rng, const std::string& name,
                   double max_footprint = 1.0) {
  Json part;
  if (shape == "box" || shape == "base") {  // a base: a large, low box that can carry another
    const bool base = shape == "base";
    const double a =
        std::min(max_footprint, base ? rng.uniform(0.16, 0.3) : rng.uniform(0.06, 0.24));
    const double b =
        std::min(max_footprint, base ? rng.uniform(0.12, 0.22) : rng.uniform(0.05, 0.16));
    part = {{"box",
             {{"size",
               Json::array({a, b, base ? rng.uniform(0.05, 0.14) : rng.uniform(0.04, 0.22)})}}}};
    part["transform"] = {
        {"translation", Json::array({0.0, 0.0, part["box"]["size"][2].get<double>() / 2})}};
    part["material"] = material(rng, rng.bernoulli(0.6));
  } else if (shape == "cylinder") {
    part = {{"cylinder",
             {{"radius", std::min(max_footprint / 2, rng.uniform(0.03, 0.055))},
              {"height", rng.uniform(0.06, 0.2)}}}};
    part["material"] = material(rng, rng.bernoulli(0.5));
  } else {  // cup or bowl: an open revolved shell
    const bool bowl = shape == "bowl";
    const double r =
        std::min(max_footprint / 2, bowl ? rng.uniform(0.06, 0.11) : rng.uniform(0.035, 0.05));
    const double h = bowl ? rng.uniform(0.045, 0.08) : rng.uniform(0.07, 0.11), w = 0.004;
    const double rb = bowl ? r * rng.uniform(0.45, 0.6) : r * rng.uniform(0.8, 0.95);
    Json profile =
        Json::array({Json::array({0.0, 0.0}), Json::array({rb, 0.0}), Json::array({r, h}),
                     Json::array({r - w, h}), Json::array({rb - w, w}), Json::array({0.0, w})});
    part = {{"revolve", {{"profile", profile}, {"segments", 48}}}};
    part["material"] = material(rng, false);
  }
  return {{"name", name},
          {"category", shape == "base" ? "box" : shape},
          {"parts", Json::array({part})}};
}

std::string shapeOf(const Json& obj) {
  const Json& p = obj.at("parts").at(0);
  if (obj.value("category", std::string()) == "bowl" ||
      obj.value("category", std::string()) == "cup")
    return obj["category"];
  if (p.contains("box")) return "box";
  if (p.contains("cylinder")) return "cylinder";
  if (p.contains("revolve")) return "cup";
  return "other";
}

//! A footprint on the table: convex polygon (table frame, metres).
using Footprint = std::vector<cv::Point2f>;

Footprint footprintOf(const std::string& shape, const Eigen::AlignedBox3d& b,
                      const Eigen::Isometry3d& T) {
  Footprint f;
  if (shape == "box" || shape == "other") {
    for (const auto& [x, y] : {std::pair{b.min().x(), b.min().y()},
                               {b.max().x(), b.min().y()},
                               {b.max().x(), b.max().y()},
                               {b.min().x(), b.max().y()}}) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(x, y, 0);
      f.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
  } else {
    // Circumscribed 24-gon: the polygon contains the circle.
    const double r = std::max(b.max().x(), b.max().y()) / std::cos(M_PI / 24);
    const Eigen::Vector3d c = T * Eigen::Vector3d(b.center().x(), b.center().y(), 0);
    for (int k = 0; k < 24; ++k)
      f.emplace_back(static_cast<float>(c.x() + r * std::cos(2 * M_PI * k / 24)),
                     static_cast<float>(c.y() + r * std::sin(2 * M_PI * k / 24)));
  }
  return f;
}

//! Support function: the largest projection of the footprint's points on `dir`.
double support(const Footprint& f, const Eigen::Vector2d& dir) {
  double s = -1e9;
  for (const auto& p : f) s = std::max(s, p.x * dir.x() + p.y * dir.y());
  return s;
}

//! True when the footprints overlap by more than a contact (area > 1 mm²).
bool overlaps(const Footprint& a, const Footprint& b) {
  std::vector<cv::Point2f> inter;
  return cv::intersectConvexConvex(a, b, inter, true) > 1e-6f;
}

Footprint shifted(const Footprint& f, const Eigen::Vector2d& d) {
  Footprint g = f;
  for (auto& p : g) p += cv::Point2f(static_cast<float>(d.x()), static_cast<float>(d.y()));
  return g;
}

struct Item {
  Json json;
  ObjectEntry entry;
  std::string shape;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // model in world (table top z = 0)
  Footprint footprint;
  double top = 0;  // height of its top [m]
  int on = -1, touching = -1;
};

//! How a scene of each kind is composed: objects on the table, on others, against others.
struct Recipe {
  int table_objects = 1;
  int stacked = 0;         // objects placed on a box
  int touching = 0;        // of the table objects, placed against one already placed
  int occluding = 0;       // placed in front of one already placed (towards the camera)
  double round_share = 0;  // probability that a table object is round
  double gap_min = 0.04;   // free space between isolated objects [m]
};

Recipe recipeFor(TableTopKind kind, Rng& rng) {
  Recipe r;
  switch (kind) {
    case TableTopKind::Boxes:
      r.table_objects = static_cast<int>(rng.uniformInt(1, 3));
      break;
    case TableTopKind::Stacked:
      r.table_objects = static_cast<int>(rng.uniformInt(1, 3));
      r.stacked = static_cast<int>(rng.uniformInt(1, std::min(2, r.table_objects)));
      break;
    case TableTopKind::Occluded:
      r.table_objects = static_cast<int>(rng.uniformInt(1, 2));
      r.occluding = static_cast<int>(rng.uniformInt(1, 2));
      r.round_share = 0.4;
      break;
    case TableTopKind::Cylinders:
      r.table_objects = static_cast<int>(rng.uniformInt(1, 4));
      r.round_share = 1.0;
      r.gap_min = 0.03;
      break;
    case TableTopKind::Mixed:
      r.table_objects = static_cast<int>(rng.uniformInt(3, 5));
      r.touching = static_cast<int>(rng.uniformInt(1, 2));
      r.round_share = 0.5;
      r.gap_min = 0.02;
      break;
    case TableTopKind::Complex:
      r.table_objects = static_cast<int>(rng.uniformInt(6, 9));
      r.touching = static_cast<int>(rng.uniformInt(2, 4));
      r.stacked = static_cast<int>(rng.uniformInt(0, 2));
      r.occluding = static_cast<int>(rng.uniformInt(0, 1));
      r.round_share = 0.5;
      r.gap_min = 0.01;
      break;
  }
  return r;
}

}  // namespace

std::string toString(TableTopKind kind) {
  for (const auto& [k, n] : kindNames())
    if (k == kind) return n;
  return "?";
}

TableTopKind tableTopKindFromString(const std::string& name) {
  for (const auto& [k, n] : kindNames())
    if (name == n) return k;
  throw InvalidArgument("table-top kind '" + name +
                        "': not one of boxes, stacked, occluded, cylinders, mixed, complex");
}

void TableTopRigOptions::validate() const {
  kinect.validate();
  requireField(camera_distance_min_m > 0.3, "TableTopRigOptions.camera_distance_min_m",
               camera_distance_min_m, "must be > 0.3");
  requireField(camera_distance_max_m >= camera_distance_min_m,
               "TableTopRigOptions.camera_distance_max_m", camera_distance_max_m,
               "must be >= camera_distance_min_m");
  requireField(
      elevation_min_deg > 5 && elevation_min_deg <= elevation_max_deg && elevation_max_deg < 90,
      "TableTopRigOptions.elevation_min_deg", elevation_min_deg,
      "must be in (5, elevation_max_deg], max < 90");
  requireField(azimuth_max_deg >= 0 && azimuth_max_deg <= 90, "TableTopRigOptions.azimuth_max_deg",
               azimuth_max_deg, "must be in [0, 90]");
  requireField(table_size_x_m >= 0.6 && table_size_y_m >= 0.5, "TableTopRigOptions.table_size_x_m",
               table_size_x_m, "the table must be at least 0.6 x 0.5 m");
  requireField(table_height_m > 0, "TableTopRigOptions.table_height_m", table_height_m,
               "must be > 0");
  if (object_set) {
    const ObjectSet s =
        objectSetFromJson(*object_set, "TableTopRigOptions.object_set", object_set_dir);
    if (s.objects.empty()) throw InvalidArgument("TableTopRigOptions.object_set: no objects");
  }
}

Json TableTopSample::toJson() const {
  Json objs = Json::array();
  for (const auto& o : objects)
    objs.push_back({{"name", o.name},
                    {"shape", o.shape},
                    {"label", o.label},
                    {"size", Json::array({o.size.x(), o.size.y(), o.size.z()})},
                    {"on_top_of", o.on_top_of},
                    {"touching", o.touching},
                    {"points", o.points}});
  const Eigen::Matrix4d M = camera.T_camera_in_world().matrix();
  Json T = Json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.push_back(M(r, c));
  return {{"objects", objs}, {"camera", {{"T_camera_in_world", T}}}};
}

TableTopRig::TableTopRig(const TableTopRigOptions& o) : options_(o) { o.validate(); }

Eigen::Isometry3d TableTopRig::cameraPose(const Eigen::Vector3d& u,
                                          const Eigen::Vector3d& target) const {
  const TableTopRigOptions& o = options_;
  const double dist =
      o.camera_distance_min_m + u.x() * (o.camera_distance_max_m - o.camera_distance_min_m);
  const double elev =
      (o.elevation_min_deg + u.y() * (o.elevation_max_deg - o.elevation_min_deg)) * kRadPerDeg;
  const double azim = (2 * u.z() - 1) * o.azimuth_max_deg * kRadPerDeg;
  Eigen::Matrix3d R;  // columns: camera x, y, z in the world (x right, y down, z forward)
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, std::cos(elev), -std::sin(elev));
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(azim, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  T.translation() = target - dist * T.linear().col(2);
  return T;
}

TableTopSample TableTopRig::render(Renderer& renderer, int index, std::uint64_t seed) const {
  return render(renderer, arrange(index, seed),
                deriveSeed(seed, 1000 + static_cast<std::uint64_t>(index)));
}

namespace {

// One arrangement being built (TableTopRig::arrange): the items placed so far, drawn and posed
// with one random stream in a fixed order (the arrangement depends only on the seed).
struct Placer {
  const TableTopRigOptions& o;
  Rng& rng;
  const Recipe& recipe;
  std::vector<Json> user;  // the user's object set, if any
  std::vector<Item> items;
  int drawn = 0;
  double region_x = 0, region_y = 0;

  // Draws an object: from the user's set (a random one), or a built-in one of the wanted shape.
  Item draw(bool round, bool box_only, double max_footprint, bool base = false) {
    Json j;
    const std::string name = "object" + std::to_string(drawn++);
    if (!user.empty()) {
      j = user[static_cast<std::size_t>(
          rng.uniformInt(0, static_cast<std::int64_t>(user.size()) - 1))];
    } else if (box_only || !round) {
      j = builtinObject(base ? "base" : "box", rng, name, max_footprint);
    } else {
      const double u = rng.uniform();
      j = builtinObject(u < 0.5 ? "cylinder" : u < 0.75 ? "cup" : "bowl", rng, name, max_footprint);
    }
    Item it;
    it.json = j;
    it.entry = objectFromJson(j, "table-top object " + j.value("name", name), o.object_set_dir);
    it.shape = shapeOf(j);
    return it;
  }
  // Poses an item standing at (x, y) on a surface at height z, turned by yaw.
  static void pose(Item& it, double x, double y, double z, double yaw) {
    const Eigen::AlignedBox3d b = it.entry.model->bounds();
    it.T = Eigen::Translation3d(x, y, z - b.min().z()) *
           Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::Translation3d(-b.center().x(), -b.center().y(), 0);
    it.footprint = footprintOf(it.shape, b, it.T);
    it.top = z + b.sizes().z();
  }
  // Whether footprint `f` keeps `gap` from every item standing on the table (but `except`) and
  // stays 2 cm inside the table's edge.
  bool freeOf(const Footprint& f, double gap, int except) const {
    for (std::size_t k = 0; k < items.size(); ++k) {
      if (static_cast<int>(k) == except || items[k].on >= 0) continue;
      Footprint grown = items[k].footprint;
      const cv::Point2f c =
          std::accumulate(grown.begin(), grown.end(), cv::Point2f(0, 0)) * (1.0f / grown.size());
      for (auto& p : grown) {
        const cv::Point2f d = p - c;
        const float n = std::max(1e-6f, std::hypot(d.x, d.y));
        p += d * (static_cast<float>(gap) / n);
      }
      if (overlaps(f, grown)) return false;
    }
    for (const auto& p : f)
      if (std::abs(p.x) > o.table_size_x_m / 2 - 0.02 ||
          std::abs(p.y) > o.table_size_y_m / 2 - 0.02)
        return false;
    return true;
  }
  void placeOnTable();
  void placeOccluders();
  void placeStacked();
};

// Objects on the table: isolated ones first, then some against an already placed one.
void Placer::placeOnTable() {
  for (int n = 0; n < recipe.table_objects; ++n) {
    const bool against = n > 0 && n >= recipe.table_objects - recipe.touching;
    for (int attempt = 0; attempt < 60; ++attempt) {
      const bool base = n < recipe.stacked;  // carriers for the stacked objects below
      Item it = draw(!base && rng.bernoulli(recipe.round_share), false, 1.0, base);
      if (against && !items.empty()) {
        const int k =
            static_cast<int>(rng.uniformInt(0, static_cast<std::int64_t>(items.size()) - 1));
        // Same yaw as a box neighbour (faces in contact), then pushed along a direction until
        // the footprints' projections touch (+ 0-4 mm): a separating axis, no interpenetration.
        const double yaw = it.shape == "box" && items[k].shape == "box"
                               ? std::atan2(items[k].T.linear()(1, 0), items[k].T.linear()(0, 0))
                               : rng.uniform(0, M_PI);
        pose(it, 0, 0, 0, yaw);
        const double a =
            yaw + (rng.bernoulli(0.5) ? 0.0 : M_PI / 2) + (rng.bernoulli(0.5) ? 0.0 : M_PI);
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        const double dist =
            support(items[k].footprint, dir) + support(it.footprint, -dir) + rng.uniform(0, 0.004);
        const Eigen::Vector2d shift = dir * dist;
        it.T.pretranslate(Eigen::Vector3d(shift.x(), shift.y(), 0));
        it.footprint = shifted(it.footprint, shift);
        if (!freeOf(it.footprint, 0.0, k)) continue;
        it.touching = k;
      } else {
        pose(it, rng.uniform(-region_x / 2, region_x / 2), rng.uniform(-region_y / 2, region_y / 2),
             0, rng.uniform(0, M_PI));
        if (!freeOf(it.footprint, recipe.gap_min, -1)) continue;
      }
      items.push_back(std::move(it));
      break;
    }
  }
}

// Occluders: in front of a placed object (smaller y, towards the camera), shifted sideways.
void Placer::placeOccluders() {
  for (int n = 0; n < recipe.occluding && !items.empty(); ++n)
    for (int attempt = 0; attempt < 60; ++attempt) {
      const int k =
          static_cast<int>(rng.uniformInt(0, static_cast<std::int64_t>(items.size()) - 1));
      Item it = draw(rng.bernoulli(recipe.round_share), false, 1.0);
      pose(it, 0, 0, 0, rng.uniform(0, M_PI));
      const Eigen::Vector2d dir(0, -1);
      const double dist =
          support(items[k].footprint, dir) + support(it.footprint, -dir) + rng.uniform(0.02, 0.08);
      const Eigen::Vector3d t = items[k].T.translation();
      const Eigen::Vector2d shift(t.x() + rng.uniform(-0.05, 0.05), 0);
      Eigen::Vector2d move = shift + dir * dist;
      it.T.pretranslate(Eigen::Vector3d(move.x(), move.y(), 0));
      it.footprint = shifted(it.footprint, move);
      if (!freeOf(it.footprint, 0.01, -1)) continue;
      items.push_back(std::move(it));
      break;
    }
}

// Stacked: a smaller box whose footprint lies inside the top face of a box.
void Placer::placeStacked() {
  for (int n = 0; n < recipe.stacked; ++n)
    for (int attempt = 0; attempt < 60; ++attempt) {
      std::vector<int> boxes;
      for (std::size_t k = 0; k < items.size(); ++k)
        if (items[k].shape == "box" && items[k].top < 0.35) boxes.push_back(static_cast<int>(k));
      if (boxes.empty()) break;
      const int k = boxes[static_cast<std::size_t>(
          rng.uniformInt(0, static_cast<std::int64_t>(boxes.size()) - 1))];
      const Eigen::Vector3d s = items[k].entry.model->bounds().sizes();
      Item it = draw(false, true, 0.8 * std::min(s.x(), s.y()));
      const double base_yaw = std::atan2(items[k].T.linear()(1, 0), items[k].T.linear()(0, 0));
      const Eigen::Vector3d c = items[k].T * items[k].entry.model->bounds().center();
      pose(it, c.x() + rng.uniform(-0.02, 0.02), c.y() + rng.uniform(-0.02, 0.02), items[k].top,
           base_yaw + rng.uniform(-0.1, 0.1));
      bool inside = true;
      for (const auto& p : it.footprint)
        inside &= cv::pointPolygonTest(items[k].footprint, p, false) >= 0;
      bool clear = true;  // nothing else on that box yet
      for (const auto& other : items) clear &= other.on != k;
      if (!inside || !clear) continue;
      it.on = k;
      items.push_back(std::move(it));
      break;
    }
}

}  // namespace

TableTopArrangement TableTopRig::arrange(int index, std::uint64_t seed) const {
  const TableTopRigOptions& o = options_;
  Rng rng(deriveSeed(seed,
                     static_cast<std::uint64_t>(index) * 16 + static_cast<std::uint64_t>(o.kind)));
  const Recipe recipe = recipeFor(o.kind, rng);
  Placer placer{o, rng, recipe, {}, {}, 0, 0, 0};
  if (o.object_set)
    for (const auto& j : o.object_set->at("objects")) placer.user.push_back(j);
  placer.region_x = std::min(0.7, o.table_size_x_m - 0.3);
  placer.region_y = std::min(0.45, o.table_size_y_m - 0.3);
  placer.placeOnTable();
  placer.placeOccluders();
  placer.placeStacked();

  TableTopArrangement out;
  for (const auto& it : placer.items) out.objects.push_back({it.json, it.T, it.on, it.touching});
  // The camera: above the table's near edge looking at a point near its centre.
  const Eigen::Vector3d u(rng.uniform(), rng.uniform(), rng.uniform());
  out.T_camera_in_world =
      cameraPose(u, Eigen::Vector3d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.05));
  return out;
}

TableTopSample TableTopRig::render(Renderer& renderer, const TableTopArrangement& arrangement,
                                   std::uint64_t seed) const {
  const TableTopRigOptions& o = options_;
  Rng rng(seed);
  std::vector<ObjectEntry> entries;
  for (const auto& a : arrangement.objects)
    entries.push_back(objectFromJson(a.object,
                                     "table-top object " + a.object.value("name", std::string("?")),
                                     o.object_set_dir));
  // The scene: table, floor and wall (cropped later, as mOSD crops them), objects, lights.
  Scene scene;
  auto box = [](const Eigen::Vector3d& size, const Eigen::Vector3d& centre, const Json& mat,
                const std::string& name) {
    Json j = {{"name", name},
              {"parts",
               Json::array({{{"box", {{"size", Json::array({size.x(), size.y(), size.z()})}}},
                             {"transform",
                              {{"translation", Json::array({centre.x(), centre.y(), centre.z()})}}},
                             {"material", mat}}})}};
    return objectFromJson(j, name).model;
  };
  Json wood = {{"color", rgbJson(Eigen::Vector3d(rng.uniform(0.45, 0.85), rng.uniform(0.35, 0.65),
                                                 rng.uniform(0.2, 0.5)))},
               {"texture",
                {{"width", 128},
                 {"height", 128},
                 {"background", "#ffffff"},
                 {"layers", Json::array({{{"type", "noise"},
                                          {"amplitude", 0.12},
                                          {"scale", 0.05},
                                          {"seed", rng.uniformInt(1, 1 << 30)}}})}}}};
  scene.objects.push_back(
      {box({o.table_size_x_m, o.table_size_y_m, 0.03}, {0, 0, -0.015}, wood, "table"),
       Eigen::Isometry3d::Identity(), kTableId});
  scene.objects.push_back(
      {box({6, 6, 0.02}, {0, 0, -o.table_height_m - 0.01}, {{"color", "#807870"}}, "floor"),
       Eigen::Isometry3d::Identity(), kSurroundId});
  scene.objects.push_back({box({6, 0.05, 3}, {0, o.table_size_y_m / 2 + rng.uniform(0.3, 1.5), 0},
                               {{"color", "#d8d4c8"}}, "wall"),
                           Eigen::Isometry3d::Identity(), kSurroundId});
  for (std::size_t k = 0; k < entries.size(); ++k)
    scene.objects.push_back({entries[k].model, arrangement.objects[k].T_model_in_world,
                             kFirstObjectId + static_cast<std::int32_t>(k)});
  Light key;
  key.vector = Eigen::Vector3d(rng.uniform(-0.6, 0.6), rng.uniform(0.2, 0.8), -1.0);
  key.intensity = static_cast<float>(rng.uniform(0.5, 0.75));
  Light fill;
  fill.vector = Eigen::Vector3d(rng.uniform(-0.8, 0.8), rng.uniform(-0.5, 0.5), -0.5);
  fill.intensity = static_cast<float>(rng.uniform(0.15, 0.3));
  scene.lights = {key, fill};
  scene.background.color = Rgb(0.6f, 0.6f, 0.6f);

  const Eigen::Isometry3d& T_cam = arrangement.T_camera_in_world;
  const KinectSensor sensor(o.kinect);
  TableTopSample out;
  out.camera = sensor.camera(T_cam);
  if (o.ideal_sensor) {
    RenderResult r = renderer.render(scene, out.camera);
    out.image.color = r.color;
    out.image.depth = r.depth.clone();
    out.image.ideal_depth = r.depth;
    out.image.object_id = r.object_id;
  } else {
    out.image = sensor.render(renderer, scene, T_cam, deriveSeed(seed, 1));
  }

  // Labels (mOSD): 0 invalid or cropped, 1 table, 20 + 10 k objects.
  RgbdFrame frame;
  frame.color = out.image.color;
  frame.depth = out.image.depth.clone();
  frame.camera = out.camera;
  const int W = frame.depth.cols, H = frame.depth.rows;
  out.labels.assign(static_cast<std::size_t>(W) * H, 0);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    PlacedObject p;
    p.name = entries[k].name;
    p.shape = shapeOf(arrangement.objects[k].object);
    p.label = static_cast<std::uint32_t>(20 + 10 * k);
    p.T_model_in_world = arrangement.objects[k].T_model_in_world;
    p.size = entries[k].model->bounds().sizes();
    p.on_top_of = arrangement.objects[k].on_top_of;
    p.touching = arrangement.objects[k].touching;
    out.objects.push_back(p);
  }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      float& z = frame.depth.at<float>(v, u);
      const std::int32_t id = out.image.object_id.at<std::int32_t>(v, u);
      if (!(z > 0) || id == kSurroundId || id == 0) {
        z = 0;
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (id == kTableId) {
        out.labels[i] = 1;
      } else {
        const std::size_t k = static_cast<std::size_t>(id - kFirstObjectId);
        out.labels[i] = out.objects[k].label;
        ++out.objects[k].points;
      }
    }
  out.cloud = toOrganizedCloud(frame);
  return out;
}

Json writeTableTopDataset(const std::string& dir, const TableTopRigOptions& options, int scenes,
                          std::uint64_t seed, const ProgressOptions& progress_options) {
  requireField(scenes >= 1, "writeTableTopDataset: scenes", scenes, "must be >= 1");
  const TableTopRig rig(options);
  std::filesystem::create_directories(dir);
  Renderer renderer;
  Json list = Json::array();
  Progress progress("synth tabletop", static_cast<std::size_t>(scenes), progress_options);
  for (int n = 0; n < scenes; ++n) {
    const TableTopSample s = rig.render(renderer, n, seed);
    const std::string file = toString(options.kind) + std::to_string(n) + ".pcd";
    io::writePcd((std::filesystem::path(dir) / file).string(), *s.cloud, s.labels);
    Json j = s.toJson();
    j["file"] = file;
    list.push_back(j);
    progress.advance();
  }
  progress.finish();
  Json doc = {
      {"format", "mop-tabletop-dataset"},
      {"version", 1},
      {"kind", toString(options.kind)},
      {"seed", seed},
      {"sensor", options.ideal_sensor ? "ideal" : "kinect"},
      {"object_set",
       options.object_set ? options.object_set->value("name", std::string("user")) : "builtin"},
      {"scenes", list}};
  writeJsonFile((std::filesystem::path(dir) / "dataset.json").string(), doc);
  return doc;
}

namespace {

Json revolvePart(const std::vector<std::array<double, 2>>& profile, Json mat) {
  return {{"revolve", {{"profile", profile}, {"segments", 48}}}, {"material", std::move(mat)}};
}

// One object of the "cylinder" (round) class, variant `kind`: 0 a closed cylinder (radius
// 2.5-12 cm, height 4-25 cm: cans, jars, tins), 1 an open cup or mug (a handle half the time),
// 2 an open bowl (curved wall, flaring), 3 two closed cylinders stacked.
Json roundObject(Rng& rng, int kind) {
  Json parts = Json::array();
  if (kind == 0) {
    Json p = {
        {"cylinder", {{"radius", rng.uniform(0.025, 0.12)}, {"height", rng.uniform(0.04, 0.25)}}}};
    p["material"] = material(rng, rng.bernoulli(0.5));
    parts.push_back(p);
  } else if (kind == 1) {
    const double rb = rng.uniform(0.025, 0.05), rt = rb * rng.uniform(1.0, 1.3),
                 h = rng.uniform(0.06, 0.14), wall = rng.uniform(0.0025, 0.005);
    parts.push_back(revolvePart(
        {{0, 0}, {rb, 0}, {rt, h}, {rt - wall, h}, {rb - wall, wall * 1.5}, {0, wall * 1.5}},
        material(rng, rng.bernoulli(0.5))));
    if (rng.bernoulli(0.5)) {
      const double reach = rng.uniform(0.018, 0.03), z0 = 0.8 * h, z1 = 0.3 * h;
      Json path = Json::array();
      for (int i = 0; i <= 10; ++i) {
        const double t = i / 10.0, z = z0 + (z1 - z0) * t;
        const double r = rb + (rt - rb) * z / h - wall / 2 + reach * std::sin(t * M_PI);
        path.push_back(Json::array({r, 0.0, z}));
      }
      parts.push_back(
          {{"tube", {{"path", path}, {"radius", rng.uniform(0.004, 0.007)}, {"segments", 12}}},
           {"material", material(rng, false)}});
    }
  } else if (kind == 2) {
    const double R = rng.uniform(0.05, 0.12), h = R * rng.uniform(0.35, 0.8),
                 rb = R * rng.uniform(0.35, 0.6), wall = rng.uniform(0.003, 0.006);
    // Outer wall from the foot to the rim along a quarter ellipse, then the inner wall back.
    std::vector<std::array<double, 2>> prof = {{0, 0}};
    const int n = 8;
    for (int i = 0; i <= n; ++i) {
      const double a = 0.5 * M_PI * i / n;
      prof.push_back({rb + (R - rb) * std::sin(a), h * (1 - std::cos(a))});
    }
    for (int i = n; i >= 0; --i) {
      const double a = 0.5 * M_PI * i / n;
      prof.push_back({std::max(0.0, rb + (R - rb) * std::sin(a) - wall),
                      wall + (h - wall) * (1 - std::cos(a))});
    }
    prof.push_back({0, wall});
    parts.push_back(revolvePart(prof, material(rng, rng.bernoulli(0.5))));
  } else {
    const double r0 = rng.uniform(0.03, 0.1), h0 = rng.uniform(0.03, 0.12);
    const double r1 = r0 * rng.uniform(0.8, 1.0), h1 = rng.uniform(0.03, 0.12);
    Json a = {{"cylinder", {{"radius", r0}, {"height", h0}}}};
    a["material"] = material(rng, rng.bernoulli(0.5));
    Json b = {{"cylinder", {{"radius", r1}, {"height", h1}}},
              {"transform", {{"translation", Json::array({0.0, 0.0, h0})}}}};
    b["material"] = material(rng, rng.bernoulli(0.5));
    parts.push_back(a);
    parts.push_back(b);
  }
  return parts;
}

Json boxPart(double a, double b, double h, double x, double y, double z0, Json mat,
             double rz_deg = 0) {
  Json t = {{"translation", Json::array({x, y, z0 + h / 2})}};
  if (rz_deg != 0) t["rotation_deg"] = Json::array({0.0, 0.0, rz_deg});
  return {{"box", {{"size", Json::array({a, b, h})}}}, {"transform", t}, {"material", mat}};
}

// One object of the "box" class, variant `kind` (the same four-way variety as roundObject's): 0
// a closed box (sides 4-30 cm, height 3-30 cm), 1 an open box or tray (walls, no top), 2 two
// closed boxes stacked, 3 a box with a lid a little wider than the box.
Json boxObject(Rng& rng, int kind) {
  Json parts = Json::array();
  if (kind == 0) {
    const double a = rng.uniform(0.04, 0.3), b = rng.uniform(0.04, 0.3), h = rng.uniform(0.03, 0.3);
    parts.push_back(boxPart(a, b, h, 0, 0, 0, material(rng, rng.bernoulli(0.5))));
  } else if (kind == 1) {
    const double a = rng.uniform(0.08, 0.3), b = rng.uniform(0.08, 0.3),
                 h = rng.uniform(0.04, 0.15), t = rng.uniform(0.004, 0.01);
    const Json mat = material(rng, rng.bernoulli(0.5));
    parts.push_back(boxPart(a, b, t, 0, 0, 0, mat));  // bottom
    for (int s : {-1, 1}) {
      parts.push_back(boxPart(a, t, h, 0, s * (b - t) / 2, 0, mat));
      parts.push_back(boxPart(t, b - 2 * t, h, s * (a - t) / 2, 0, 0, mat));
    }
  } else if (kind == 2) {
    const double a0 = rng.uniform(0.06, 0.3), b0 = rng.uniform(0.06, 0.3),
                 h0 = rng.uniform(0.03, 0.15);
    const double a1 = a0 * rng.uniform(0.6, 1.0), b1 = b0 * rng.uniform(0.6, 1.0),
                 h1 = rng.uniform(0.03, 0.15), rz = rng.uniform(-20.0, 20.0);
    parts.push_back(boxPart(a0, b0, h0, 0, 0, 0, material(rng, rng.bernoulli(0.5))));
    parts.push_back(boxPart(a1, b1, h1, 0, 0, h0, material(rng, rng.bernoulli(0.5)), rz));
  } else {
    const double a = rng.uniform(0.06, 0.3), b = rng.uniform(0.06, 0.3), h = rng.uniform(0.04, 0.2),
                 e = rng.uniform(0.002, 0.006), lid = rng.uniform(0.01, 0.04);
    const Json body = material(rng, rng.bernoulli(0.5));
    parts.push_back(boxPart(a, b, h, 0, 0, 0, body));
    parts.push_back(boxPart(a + 2 * e, b + 2 * e, lid, 0, 0, h - lid + 0.002,
                            rng.bernoulli(0.5) ? body : material(rng, rng.bernoulli(0.5))));
  }
  return parts;
}

}  // namespace

Json primitiveShapeObjectSet(int per_class, std::uint64_t seed, bool varied) {
  if (per_class < 1) throw InvalidArgument("primitiveShapeObjectSet: per_class must be >= 1");
  Rng rng(seed);
  Json objects = Json::array();
  for (int k = 0; k < per_class; ++k) {
    const std::string box = "box_" + std::to_string(k), cyl = "cylinder_" + std::to_string(k);
    if (varied) {
      objects.push_back({{"name", box}, {"category", "box"}, {"parts", boxObject(rng, k % 4)}});
      objects.push_back(
          {{"name", cyl}, {"category", "cylinder"}, {"parts", roundObject(rng, k % 4)}});
      continue;
    }
    // The closed boxes and cylinders only.
    const double a = rng.uniform(0.04, 0.3), b = rng.uniform(0.04, 0.3), h = rng.uniform(0.03, 0.3);
    Json bp = {{"box", {{"size", Json::array({a, b, h})}}},
               {"transform", {{"translation", Json::array({0.0, 0.0, h / 2})}}}};
    bp["material"] = material(rng, rng.bernoulli(0.6));
    objects.push_back({{"name", box}, {"category", "box"}, {"parts", Json::array({bp})}});
    objects.push_back({{"name", cyl}, {"category", "cylinder"}, {"parts", roundObject(rng, 0)}});
  }
  return {{"format", "mop-object-set"},
          {"version", 1},
          {"name", varied ? "shapes-varied" : "shapes"},
          {"objects", objects}};
}

}  // namespace mop::sim
