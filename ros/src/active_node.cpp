// mop_active_node: active recognition of a held object (sec. 3.5, Algorithm 1) as a ROS 1 node.
// Every view of the object arrives as the eye image `image` (sensor_msgs/Image, bgr8 or rgb8)
// with its object mask `mask` (mono8, 255 = object, the in-hand segmenter's output, same header
// stamp), and the arm's encoder readings on `joint_states` (sensor_msgs/JointState, the rig's ten
// torso + arm joints by name, or all ten in chain order without names); the joint state nearest
// in time to the image (within ~joint_tolerance) gives the measured viewpoint (Eq. 11-12). Each
// view runs one step of the recognition session (the first view initialises the particle
// filter, every later one moves it by the measured change of viewpoint and weights it by the
// observation), then plans the next view, and publishes
//   ~probabilities   std_msgs/Float64MultiArray: p(object) in memory order; layout.dim[0] has
//                    label "objects" and size = the number of objects
//   ~object_names    std_msgs/String (latched): the memory's object names, one per line, in the
//                    order of ~probabilities
//   ~decision        std_msgs/String: the most probable object's name
//   ~next_viewpoint  geometry_msgs/Vector3Stamped: the viewpoint to turn the object to, x = θ
//                    (elevation), y = φ (azimuth) [rad] on the object's view sphere (hand frame
//                    N of Eq. 11-12), z = the planner's utility; header stamp = the image's
// The service ~reset (std_srvs/Empty) starts a new object (re-reading ~object_offset). The
// recogniser's parameters are those of `mop active recognize` with '-' as '_' (~particles_per_
// object, ~criterion, ~recognizer, ~random, ~boost, ...; same defaults), ~seed its --trial-seed.
// Per-step time is logged (ROS_INFO). SIGINT shuts the node down cleanly (exit status 0).

#include <geometry_msgs/Vector3Stamped.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "mop/active/object_memory.hpp"
#include "mop/active/recognizer_settings.hpp"
#include "mop/active/sim_environment.hpp"
#include "mop/core/error.hpp"
#include "mop/core/version.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "node_main.hpp"

namespace {

using namespace mop::active;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

template <class T>
void readParam(const ros::NodeHandle& pnh, const std::string& name, T& value) {
  if (pnh.hasParam(name) && !pnh.getParam(name, value))
    throw mop::InvalidArgument("~" + name + ": wrong type");
}

// The recogniser's settings from the private parameters (unset ones keep the CLI's defaults).
RecognizerSettings settingsFromParameters(const ros::NodeHandle& pnh) {
  RecognizerSettings s;
  for (const auto& [name, v] : {std::pair{"particles_per_object", &s.particles_per_object},
                                {"planning_particles", &s.planning_particles},
                                {"mixture_prediction", &s.mixture_prediction},
                                {"knn_k", &s.knn_k},
                                {"boost_views", &s.boost_views}})
    readParam(pnh, name, *v);
  for (const auto& [name, v] : {std::pair{"likelihood_sigma", &s.sigma},
                                {"tail_dof", &s.tail_dof},
                                {"redraw", &s.redraw},
                                {"motion_noise", &s.motion_noise_deg},
                                {"outside_margin", &s.outside_margin_deg},
                                {"revisit_angle", &s.revisit_deg}})
    readParam(pnh, name, *v);
  for (const auto& [name, v] : {std::pair{"planner_search", &s.search},
                                {"criterion", &s.criterion},
                                {"resampling", &s.resampling},
                                {"observation", &s.observation}})
    readParam(pnh, name, *v);
  return s;
}

// An image message as a BGR (bgr8/rgb8) or mono (mono8) cv::Mat (copied).
cv::Mat toMat(const sensor_msgs::Image& m, bool color) {
  const bool bgr = m.encoding == "bgr8", rgb = m.encoding == "rgb8", mono = m.encoding == "mono8";
  if (color ? !(bgr || rgb) : !mono)
    throw mop::DataError("image encoding '" + m.encoding + "': expected " +
                         (color ? "bgr8 or rgb8" : "mono8"));
  const int type = color ? CV_8UC3 : CV_8UC1;
  const std::size_t row = m.width * (color ? 3u : 1u);
  if (m.step < row || m.data.size() < static_cast<std::size_t>(m.step) * m.height)
    throw mop::DataError("image: data too short for its width, height and step");
  const cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), type,
                     const_cast<std::uint8_t*>(m.data.data()), m.step);
  cv::Mat out;
  if (rgb)
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else
    out = view.clone();
  return out;
}

class ActiveNode {
 public:
  ActiveNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : pnh_(pnh) {
    std::string memory_path;
    if (!pnh.getParam("memory", memory_path) || memory_path.empty())
      throw mop::InvalidArgument("~memory: required (an object memory of mop active learn)");
    memory_ = std::make_unique<ObjectMemory>(ObjectMemory::load(memory_path));  // names the file
    std::vector<double> region_deg;
    readParam(pnh, "region", region_deg);
    if (!region_deg.empty()) {
      if (region_deg.size() != 4)
        throw mop::InvalidArgument(
            "~region: four values theta_min theta_max phi_min phi_max [deg]");
      region_ = {deg2rad(region_deg[0]), deg2rad(region_deg[1]), deg2rad(region_deg[2]),
                 deg2rad(region_deg[3])};
      region_.validate();
    }
    const RecognizerSettings settings = settingsFromParameters(pnh);
    std::string recognizer = "pf";
    bool random = false, boost = false;
    int seed = 1;
    readParam(pnh, "recognizer", recognizer);
    readParam(pnh, "random", random);
    readParam(pnh, "boost", boost);
    readParam(pnh, "seed", seed);
    readParam(pnh, "histogram_bins", bins_);
    readParam(pnh, "sqrt_histogram", sqrt_histogram_);
    readParam(pnh, "joint_tolerance", joint_tolerance_);
    const TrialOptions options = settings.trial(recognizer, !random, boost, 0);
    ViewEstimateOptions vo;
    vo.region = region_;
    model_ = std::make_unique<RecognitionModel>(*memory_, vo, AppearanceClusterOptions{});
    session_ =
        std::make_unique<RecognitionSession>(*model_, options, static_cast<std::uint64_t>(seed));
    resetGeometry();

    probabilities_pub_ = pnh.advertise<std_msgs::Float64MultiArray>("probabilities", 10);
    names_pub_ = pnh.advertise<std_msgs::String>("object_names", 1, /*latch=*/true);
    decision_pub_ = pnh.advertise<std_msgs::String>("decision", 10);
    view_pub_ = pnh.advertise<geometry_msgs::Vector3Stamped>("next_viewpoint", 10);
    std_msgs::String names;
    for (const auto& o : memory_->objects()) {
      names.data += o.name + "\n";
      names_.push_back(o.name);
    }
    names_pub_.publish(names);
    reset_srv_ = pnh.advertiseService("reset", &ActiveNode::onReset, this);
    image_sub_ = nh.subscribe("image", 2, &ActiveNode::onImage, this);
    mask_sub_ = nh.subscribe("mask", 2, &ActiveNode::onMask, this);
    joints_sub_ = nh.subscribe("joint_states", 200, &ActiveNode::onJoints, this);
    ROS_INFO("mop_active_node (mop %s): %s, %zu objects, %zu keyframes, %s%s%s, seed %d",
             mop::versionString(), memory_path.c_str(), memory_->size(), memory_->keyframeCount(),
             recognizer.c_str(), random ? " random" : " planned", boost ? " boosted" : "", seed);
  }

 private:
  void resetGeometry() {
    mop::sim::InHandGeometryOptions go;
    readParam(pnh_, "object_offset", go.object_offset_m);
    go.validate();
    geometry_ = std::make_unique<mop::sim::InHandGeometry>(go);
  }

  bool onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    session_->reset();
    resetGeometry();
    image_.reset();
    mask_.reset();
    ROS_INFO("reset: a new object (object offset %.4f m)", geometry_->options().object_offset_m);
    return true;
  }

  // The latest image and mask wait for each other (same stamp) and for a joint state at their
  // time; a newer image replaces a waiting one.
  void onImage(const sensor_msgs::ImageConstPtr& m) {
    image_ = m;
    tryStep();
  }
  void onMask(const sensor_msgs::ImageConstPtr& m) {
    mask_ = m;
    tryStep();
  }
  void onJoints(const sensor_msgs::JointStateConstPtr& m) {
    joints_.push_back(m);
    while (joints_.size() > 200) joints_.pop_front();
    tryStep();
  }

  // The joint state nearest in time to `t` within the tolerance (none yet: null).
  sensor_msgs::JointStateConstPtr jointsAt(const ros::Time& t) const {
    sensor_msgs::JointStateConstPtr best;
    double best_dt = joint_tolerance_;
    for (const auto& j : joints_) {
      const double dt = std::abs((j->header.stamp - t).toSec());
      if (dt <= best_dt) {
        best = j;
        best_dt = dt;
      }
    }
    return best;
  }

  Eigen::VectorXd jointVector(const sensor_msgs::JointState& js) const {
    const mop::sim::DhChain& arm = geometry_->arm();
    Eigen::VectorXd q(static_cast<Eigen::Index>(arm.size()));
    if (js.name.empty()) {
      if (js.position.size() != arm.size())
        throw mop::DataError("joint_states: " + std::to_string(js.position.size()) +
                             " positions without names, the arm has " + std::to_string(arm.size()));
      for (std::size_t i = 0; i < arm.size(); ++i) q[static_cast<Eigen::Index>(i)] = js.position[i];
      return q;
    }
    if (js.position.size() != js.name.size())
      throw mop::DataError("joint_states: names and positions differ in number");
    std::vector<bool> seen(arm.size(), false);
    for (std::size_t i = 0; i < js.name.size(); ++i) {
      std::size_t k = 0;
      try {
        k = arm.jointIndex(js.name[i]);
      } catch (const mop::InvalidArgument&) {
        continue;  // another part of the robot
      }
      q[static_cast<Eigen::Index>(k)] = js.position[i];
      seen[k] = true;
    }
    for (std::size_t k = 0; k < arm.size(); ++k)
      if (!seen[k])
        throw mop::DataError("joint_states: no position of joint " + arm.links()[k].name);
    return q;
  }

  void tryStep() {
    if (!image_ || !mask_ || image_->header.stamp != mask_->header.stamp) return;
    const sensor_msgs::JointStateConstPtr js = jointsAt(image_->header.stamp);
    if (!js) return;  // waits for the joint state at the image's time
    const sensor_msgs::ImageConstPtr image = image_, mask = mask_;
    image_.reset();
    mask_.reset();
    try {
      step(*image, *mask, *js);
    } catch (const std::exception& e) {
      ROS_ERROR("view at %.3f dropped: %s", image->header.stamp.toSec(), e.what());
    }
  }

  void step(const sensor_msgs::Image& image_msg, const sensor_msgs::Image& mask_msg,
            const sensor_msgs::JointState& js) {
    const auto t0 = Clock::now();
    const cv::Mat bgr = toMat(image_msg, true), mask = toMat(mask_msg, false);
    if (bgr.size() != mask.size()) throw mop::DataError("mask: not the image's size");
    const Eigen::VectorXf z = inHandObservation(bgr, mask, bins_, sqrt_histogram_);
    if (z.size() != static_cast<Eigen::Index>(memory_->featureDim()))
      throw mop::DataError("~histogram_bins " + std::to_string(bins_) + " gives " +
                           std::to_string(z.size()) + " features, the memory has " +
                           std::to_string(memory_->featureDim()));
    const Viewpoint v = rigViewpoint(*geometry_, jointVector(js));
    const TrialStep s = session_->observe(z, v);
    const auto t1 = Clock::now();
    const PlannedAction plan = session_->plan(region_);
    const double update_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

    std_msgs::Float64MultiArray p;
    p.layout.dim.resize(1);
    p.layout.dim[0].label = "objects";
    p.layout.dim[0].size = static_cast<std::uint32_t>(s.probabilities.size());
    p.layout.dim[0].stride = p.layout.dim[0].size;
    p.data.assign(s.probabilities.data(), s.probabilities.data() + s.probabilities.size());
    probabilities_pub_.publish(p);
    std_msgs::String d;
    d.data = names_[static_cast<std::size_t>(s.decision)];
    decision_pub_.publish(d);
    geometry_msgs::Vector3Stamped nv;
    nv.header.stamp = image_msg.header.stamp;
    nv.header.frame_id = "object_view_sphere";
    nv.vector.x = plan.target.theta;
    nv.vector.y = plan.target.phi;
    nv.vector.z = plan.utility;
    view_pub_.publish(nv);
    ROS_INFO(
        "view %d: theta %.1f phi %.1f deg -> %s (p %.3f, entropy %.3f); next theta %.1f phi "
        "%.1f deg; %.1f ms (filter %.1f, planner %.1f)",
        session_->views(), v.theta * 180 / kPi, v.phi * 180 / kPi, d.data.c_str(),
        s.probabilities[s.decision], s.entropy, plan.target.theta * 180 / kPi,
        plan.target.phi * 180 / kPi, msSince(t0), update_ms, msSince(t1));
  }

  ros::NodeHandle pnh_;
  std::unique_ptr<ObjectMemory> memory_;
  std::vector<std::string> names_;
  ViewRegion region_;
  int bins_ = SimEnvironmentOptions{}.histogram_bins;
  bool sqrt_histogram_ = SimEnvironmentOptions{}.sqrt_histogram;
  double joint_tolerance_ = 0.05;  // [s]
  std::unique_ptr<RecognitionModel> model_;
  std::unique_ptr<RecognitionSession> session_;
  std::unique_ptr<mop::sim::InHandGeometry> geometry_;
  ros::Publisher probabilities_pub_, names_pub_, decision_pub_, view_pub_;
  ros::ServiceServer reset_srv_;
  ros::Subscriber image_sub_, mask_sub_, joints_sub_;
  sensor_msgs::ImageConstPtr image_, mask_;
  std::deque<sensor_msgs::JointStateConstPtr> joints_;
};

}  // namespace

int main(int argc, char** argv) {
  return mop::ros_nodes::nodeMain(argc, argv, "mop_active_node",
                                  [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
                                    ActiveNode node(nh, pnh);
                                    ros::spin();
                                  });
}
