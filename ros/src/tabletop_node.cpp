// mop_tabletop_node: the table-top pipeline of `mop scene` (sec. 2.6.4, with the cues beyond the
// dissertation) as a ROS 1 node. Subscribes to an organized sensor_msgs/PointCloud2 `points`
// (XYZRGB, e.g. a Kinect driver's /camera/depth_registered/points, remapped), processes the latest
// frame only (a frame that arrives while one is being processed replaces the waiting one, which
// is dropped and counted), labels the candidates with a classifier model when `~model` is set,
// and publishes
//   ~markers     visualization_msgs/MarkerArray: per candidate a box (ns "boxes") and a text
//                label (ns "labels": "category (probability)", or "#k N points" without a model)
//   ~candidates  sensor_msgs/PointCloud2 x y z rgb label: the candidates' points, label k + 1 for
//                candidate k (largest first)
// Parameters: every option of `mop scene` under its name with '-' as '_' (~bandwidth,
// ~roi_min_height, ~plain, ...; defaults as in `mop scene`), ~model, ~mode. Per-frame time is
// logged (ROS_INFO). SIGINT shuts the node down cleanly (exit status 0).

#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "mop/classify/view_classifier.hpp"
#include "mop/core/error.hpp"
#include "mop/core/version.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/table_top.hpp"
#include "mop/scene/table_top_parameters.hpp"
#include "node_main.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The scene options from the private parameters that are set (unset ones keep the defaults of
// `mop scene`), converted from XmlRpc values.
mop::scene::TableTopOptions optionsFromParameters(const ros::NodeHandle& pnh) {
  std::map<std::string, mop::scene::TableTopValue> given;
  for (const auto& p : mop::scene::tableTopParameters()) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam(p.name, v)) continue;
    switch (v.getType()) {
      case XmlRpc::XmlRpcValue::TypeBoolean:
        given[p.name] = static_cast<bool>(v);
        break;
      case XmlRpc::XmlRpcValue::TypeInt:
        given[p.name] = static_cast<std::int64_t>(static_cast<int>(v));
        break;
      case XmlRpc::XmlRpcValue::TypeDouble:
        given[p.name] = static_cast<double>(v);
        break;
      case XmlRpc::XmlRpcValue::TypeString:
        given[p.name] = static_cast<std::string>(v);
        break;
      default:
        throw mop::InvalidArgument("~" + p.name + ": expected a " + mop::scene::toString(p.type) +
                                   " parameter");
    }
  }
  return mop::scene::tableTopOptionsFrom(given);
}

// PointCloud2 → PCL cloud. The usual layout (little-endian float32 x y z and a packed rgb or rgba
// field, as Kinect drivers publish) is copied point by point; anything else goes through
// pcl::fromROSMsg, which maps fields by name (6× slower on a 640 × 480 cloud).
void toCloud(const sensor_msgs::PointCloud2& msg, mop::CloudXYZRGBA& cloud) {
  int x = -1, y = -1, z = -1, rgb = -1;
  for (const auto& f : msg.fields) {
    const bool f32 = f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
    const bool u32 = (f.datatype == sensor_msgs::PointField::UINT32 ||
                      f.datatype == sensor_msgs::PointField::FLOAT32) &&
                     f.count == 1;
    if (f.name == "x" && f32) x = static_cast<int>(f.offset);
    if (f.name == "y" && f32) y = static_cast<int>(f.offset);
    if (f.name == "z" && f32) z = static_cast<int>(f.offset);
    if ((f.name == "rgb" || f.name == "rgba") && u32) rgb = static_cast<int>(f.offset);
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  const bool plain = x >= 0 && y >= 0 && z >= 0 && rgb >= 0 && !msg.is_bigendian &&
                     msg.row_step == msg.width * msg.point_step &&
                     msg.data.size() >= n * msg.point_step;
  if (!plain) {
    pcl::fromROSMsg(msg, cloud);
    return;
  }
  cloud.width = msg.width;
  cloud.height = msg.height;
  cloud.is_dense = msg.is_dense;
  cloud.points.resize(n);
  const std::uint8_t* d = msg.data.data();
  for (std::size_t i = 0; i < n; ++i, d += msg.point_step) {
    auto& p = cloud.points[i];
    std::memcpy(&p.x, d + x, 4);
    std::memcpy(&p.y, d + y, 4);
    std::memcpy(&p.z, d + z, 4);
    std::uint32_t c;
    std::memcpy(&c, d + rgb, 4);
    p.rgba = c | 0xff000000u;  // opaque, as mop's PCD reader gives clouds without alpha
  }
  cloud.header = pcl_conversions::toPCL(msg.header);
}

class TableTopNode {
 public:
  explicit TableTopNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : options_(optionsFromParameters(pnh)) {
    std::string model;
    pnh.param<std::string>("model", model, "");
    pnh.param<std::string>("mode", mode_, "");
    if (!model.empty()) classifier_ = std::make_unique<mop::classify::ViewClassifier>(model, mode_);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    candidates_ = pnh.advertise<sensor_msgs::PointCloud2>("candidates", 2);
    sub_ = nh.subscribe("points", 1, &TableTopNode::onCloud, this);
    ROS_INFO_STREAM("mop_tabletop_node (mop "
                    << mop::versionString() << "): subscribed to " << sub_.getTopic()
                    << "; options " << mop::scene::toJson(options_).dump()
                    << (classifier_ ? "; model " + model + " mode " + classifier_->mode()
                                    : std::string("; no model")));
  }

  // Processes frames until ROS shuts down (SIGINT, rosnode kill, master gone).
  void run() {
    while (ros::ok()) {
      sensor_msgs::PointCloud2ConstPtr msg;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, std::chrono::milliseconds(100), [this] { return latest_ != nullptr; });
        msg.swap(latest_);
      }
      if (msg) process(*msg);
    }
  }

 private:
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latest_) ++dropped_;
    latest_ = msg;
    cv_.notify_one();
  }

  void process(const sensor_msgs::PointCloud2& msg) {
    const auto t0 = Clock::now();
    mop::CloudXYZRGBA cloud;
    toCloud(msg, cloud);
    const double convert_ms = msSince(t0);
    const auto t1 = Clock::now();
    const mop::scene::TableTopScene s = mop::scene::segmentTableTop(cloud, options_);
    const double scene_ms = msSince(t1);
    const auto t2 = Clock::now();
    std::vector<std::string> labels(s.candidates.size());
    if (classifier_ && !s.candidates.empty()) {
      if (cloud.height <= 1) {
        ROS_WARN_THROTTLE(10, "unorganized cloud: candidates are not classified");
      } else {
        try {
          const mop::PinholeCamera camera = mop::scene::estimateCamera(cloud);
          for (std::size_t k = 0; k < s.candidates.size(); ++k) {
            const auto p =
                classifier_->classify(mop::scene::makeCandidateView(cloud, camera, s.candidates[k]),
                                      options_.plane.seed + k);
            std::ostringstream text;
            // As mop scene's image: the label and its calibrated probability.
            text << classifier_->className(p.label) << " (" << std::fixed << std::setprecision(2)
                 << p.probabilities.at(static_cast<std::size_t>(p.label)) << ")";
            labels[k] = text.str();
          }
        } catch (const mop::Error& e) {
          ROS_WARN_STREAM("frame " << msg.header.seq << ": not classified: " << e.what());
        }
      }
    }
    const double classify_ms = msSince(t2);
    const auto t3 = Clock::now();
    publish(msg.header, cloud, s, labels);
    const double publish_ms = msSince(t3);
    std::size_t dropped;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dropped = dropped_;
    }
    ++frames_;
    ROS_INFO(
        "frame %zu (stamp %.3f): %zu candidates in %.1f ms (convert %.1f, scene %.1f, "
        "classify %.1f, publish %.1f); %zu dropped so far%s%s",
        frames_, msg.header.stamp.toSec(), s.candidates.size(), msSince(t0), convert_ms, scene_ms,
        classify_ms, publish_ms, dropped, s.message.empty() ? "" : "; ", s.message.c_str());
  }

  void publish(const std_msgs::Header& header, const mop::CloudXYZRGBA& cloud,
               const mop::scene::TableTopScene& s, const std::vector<std::string>& labels) {
    visualization_msgs::MarkerArray array;
    visualization_msgs::Marker clear;
    clear.header = header;
    clear.action = visualization_msgs::Marker::DELETEALL;
    array.markers.push_back(clear);
    const Eigen::Quaterniond q(s.plane.T_table_in_camera.rotation());
    for (std::size_t k = 0; k < s.candidates.size(); ++k) {
      const auto& c = s.candidates[k];
      const Eigen::Vector3d centre_in_table = c.box_in_table.center();
      const Eigen::Vector3d centre = s.plane.T_table_in_camera * centre_in_table;
      const Eigen::Vector3d size = c.box_in_table.sizes();
      visualization_msgs::Marker box;
      box.header = header;
      box.ns = "boxes";
      box.id = static_cast<int>(k);
      box.type = visualization_msgs::Marker::CUBE;
      box.action = visualization_msgs::Marker::ADD;
      box.pose.position.x = centre.x();
      box.pose.position.y = centre.y();
      box.pose.position.z = centre.z();
      box.pose.orientation.w = q.w();
      box.pose.orientation.x = q.x();
      box.pose.orientation.y = q.y();
      box.pose.orientation.z = q.z();
      box.scale.x = std::max(size.x(), 1e-3);
      box.scale.y = std::max(size.y(), 1e-3);
      box.scale.z = std::max(size.z(), 1e-3);
      box.color.r = 0.1f;
      box.color.g = 0.8f;
      box.color.b = 0.2f;
      box.color.a = 0.35f;
      array.markers.push_back(box);

      visualization_msgs::Marker text = box;
      text.ns = "labels";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      // Above the box's top face (table z up).
      const Eigen::Vector3d top = s.plane.T_table_in_camera *
                                  (centre_in_table + Eigen::Vector3d(0, 0, size.z() / 2 + 0.03));
      text.pose.position.x = top.x();
      text.pose.position.y = top.y();
      text.pose.position.z = top.z();
      text.pose.orientation = geometry_msgs::Quaternion();
      text.pose.orientation.w = 1;
      text.scale.x = text.scale.y = 0;
      text.scale.z = 0.04;
      text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
      if (labels[k].empty()) {
        text.text = "#" + std::to_string(k) + " " + std::to_string(c.indices.size()) + " points";
      } else {
        text.text = labels[k];
      }
      array.markers.push_back(text);
    }
    markers_.publish(array);

    pcl::PointCloud<pcl::PointXYZRGBL> out;
    for (std::size_t k = 0; k < s.candidates.size(); ++k) {
      for (int i : s.candidates[k].indices) {
        const auto& p = cloud.points[static_cast<std::size_t>(i)];
        pcl::PointXYZRGBL q;
        q.x = p.x;
        q.y = p.y;
        q.z = p.z;
        q.rgba = p.rgba;
        q.label = static_cast<std::uint32_t>(k + 1);
        out.push_back(q);
      }
    }
    out.width = static_cast<std::uint32_t>(out.size());
    out.height = 1;
    sensor_msgs::PointCloud2 msg;
    pcl::toROSMsg(out, msg);
    msg.header = header;
    candidates_.publish(msg);
  }

  mop::scene::TableTopOptions options_;
  std::string mode_;
  std::unique_ptr<mop::classify::ViewClassifier> classifier_;
  ros::Publisher markers_, candidates_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  sensor_msgs::PointCloud2ConstPtr latest_;
  std::size_t dropped_ = 0, frames_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return mop::ros_nodes::nodeMain(argc, argv, "mop_tabletop_node",
                                  [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
                                    TableTopNode node(nh, pnh);
                                    ros::AsyncSpinner spinner(1);
                                    spinner.start();
                                    node.run();
                                    spinner.stop();
                                  });
}
