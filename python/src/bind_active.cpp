// mop.active: the particle filter and next-best-view planner of chapter 3 with environments
// written in Python (a user's own robot) or the rendered iCub rig (SimEnvironment).

#include <omp.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/active/action_planner.hpp"
#include "mop/active/experiment.hpp"
#include "mop/active/object_memory.hpp"
#include "mop/active/particle_filter.hpp"
#include "mop/active/recognition_trial.hpp"
#include "mop/active/sim_environment.hpp"
#include "mop/active/view_estimate_map.hpp"
#include "mop/active/world.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/inhand_presets.hpp"

namespace mop::python {
namespace {

using active::InHandEnvironment;
using active::Viewpoint;
using active::ViewRegion;

// Calls the Python method `name` of the object behind `self` (holding the GIL); a missing method
// is an InvalidArgument naming it.
template <class... Args>
py::object callPython(const InHandEnvironment* self, const char* name, Args&&... args) {
  py::gil_scoped_acquire gil;
  py::function f = py::get_override(self, name);
  if (!f)
    throw InvalidArgument(std::string("mop.active.Environment subclass: method ") + name +
                          "() is not implemented");
  return f(std::forward<Args>(args)...);
}

// Same for optional methods: an empty result when the subclass lacks the method.
template <class... Args>
std::optional<py::object> callOptional(const InHandEnvironment* self, const char* name,
                                       Args&&... args) {
  py::gil_scoped_acquire gil;
  py::function f = py::get_override(self, name);
  if (!f) return std::nullopt;
  return f(std::forward<Args>(args)...);
}

Viewpoint viewpointFrom(const py::object& o, const char* what) {
  if (py::isinstance<Viewpoint>(o)) return o.cast<Viewpoint>();
  try {
    const auto t = o.cast<std::pair<double, double>>();
    return {t.first, t.second};
  } catch (const py::cast_error&) {
    throw InvalidArgument(std::string(what) + ": expected a Viewpoint or (theta, phi) [rad]");
  }
}

// An environment implemented in Python: every call goes to the method of the same (Python) name.
class PyEnvironment : public InHandEnvironment {
 public:
  // Every method holds the GIL for the whole call: the Python results are released with it.
  int objectCount() const override {
    py::gil_scoped_acquire gil;
    return callPython(this, "object_count").cast<int>();
  }
  void reset(int object, std::uint64_t seed) override {
    py::gil_scoped_acquire gil;
    callPython(this, "reset", object, seed);
  }
  Viewpoint measuredViewpoint() const override {
    py::gil_scoped_acquire gil;
    return viewpointFrom(callPython(this, "measured_viewpoint"), "measured_viewpoint()");
  }
  Eigen::VectorXf observe() override {
    py::gil_scoped_acquire gil;
    return vectorFromArray(callPython(this, "observe"), "observe()");
  }
  void moveTo(const Viewpoint& target) override {
    py::gil_scoped_acquire gil;
    callPython(this, "move_to", target);
  }
  ViewRegion reachable() const override {
    py::gil_scoped_acquire gil;
    const py::object r = callPython(this, "reachable");
    if (!py::isinstance<ViewRegion>(r))
      throw InvalidArgument("reachable(): expected a mop.active.ViewRegion");
    return r.cast<ViewRegion>();
  }
  // Optional: without them the joint space is unknown (empty vectors).
  Eigen::VectorXd joints() const override { return optionalVector("joints"); }
  Eigen::VectorXd jointMin() const override { return optionalVector("joint_min"); }
  Eigen::VectorXd jointMax() const override { return optionalVector("joint_max"); }
  void moveJoints(const Eigen::VectorXd& q) override {
    py::gil_scoped_acquire gil;
    callPython(this, "move_joints", vectorToArray(q));
  }

 private:
  Eigen::VectorXd optionalVector(const char* name) const {
    py::gil_scoped_acquire gil;
    const auto r = callOptional(this, name);
    return r ? vectorXdFromArray(*r, std::string(name) + "()") : Eigen::VectorXd();
  }
};

// A Python-owned environment handed to the library's factories: keeps the Python object alive
// and releases it with the GIL held (worker threads hold no GIL of their own).
class HeldEnvironment : public InHandEnvironment {
 public:
  explicit HeldEnvironment(py::object o)
      : object_(std::move(o)), env_(object_.cast<InHandEnvironment*>()) {}
  ~HeldEnvironment() override {
    py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  int objectCount() const override { return env_->objectCount(); }
  void reset(int object, std::uint64_t seed) override { env_->reset(object, seed); }
  Viewpoint measuredViewpoint() const override { return env_->measuredViewpoint(); }
  Eigen::VectorXf observe() override { return env_->observe(); }
  void moveTo(const Viewpoint& t) override { env_->moveTo(t); }
  ViewRegion reachable() const override { return env_->reachable(); }
  Eigen::VectorXd joints() const override { return env_->joints(); }
  void moveJoints(const Eigen::VectorXd& q) override { env_->moveJoints(q); }
  Eigen::VectorXd jointMin() const override { return env_->jointMin(); }
  Eigen::VectorXd jointMax() const override { return env_->jointMax(); }
  cv::Mat lastImage() const override { return env_->lastImage(); }
  Eigen::VectorXf lastKeyframeFeature() const override { return env_->lastKeyframeFeature(); }

 private:
  py::object object_;
  InHandEnvironment* env_;
};

// `env`: an Environment (used by one thread) or a callable returning a new Environment per call
// (one per worker thread). Returns the factory and the number of threads to use.
std::pair<active::EnvironmentFactory, int> factoryOf(const py::object& env) {
  if (py::isinstance<InHandEnvironment>(env)) {
    auto shared = std::make_shared<py::object>(env);
    return {[shared]() -> std::unique_ptr<InHandEnvironment> {
              py::gil_scoped_acquire gil;
              return std::make_unique<HeldEnvironment>(*shared);
            },
            1};
  }
  if (!PyCallable_Check(env.ptr()))
    throw InvalidArgument("env: expected a mop.active.Environment or a callable returning one");
  auto shared = std::make_shared<py::object>(env);
  return {[shared]() -> std::unique_ptr<InHandEnvironment> {
            py::gil_scoped_acquire gil;
            py::object e = (*shared)();
            if (!py::isinstance<InHandEnvironment>(e))
              throw InvalidArgument("env(): expected it to return a mop.active.Environment");
            return std::make_unique<HeldEnvironment>(e);
          },
          0};
}

// Runs `fn` with the GIL released and OpenMP limited to `threads` (0 = unchanged).
template <class F>
auto withThreads(int threads, F fn) {
  const int before = omp_get_max_threads();
  if (threads > 0) omp_set_num_threads(threads);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{before};
  py::gil_scoped_release unlocked;
  return fn();
}

// One recognition in steps (sec. 3.5): the filter over a learned memory and the planner; what
// runTrial does, driven by the caller (a robot, a ROS node, a notebook).
class Recognizer {
 public:
  Recognizer(active::ObjectMemory memory, const ViewRegion& region,
             const active::ParticleFilterOptions& filter,
             const active::ActionPlannerOptions& planner)
      : memory_(std::make_unique<active::ObjectMemory>(std::move(memory))), region_(region) {
    active::ViewEstimateOptions vo;
    vo.region = region;
    model_ = std::make_unique<active::RecognitionModel>(*memory_, vo,
                                                        active::AppearanceClusterOptions{});
    filter_ = std::make_unique<active::ParticleFilter>(model_->map, filter);
    planner_ = std::make_unique<active::ActionPlanner>(planner);
  }
  void start(const Eigen::VectorXf& z) {
    filter_->initialize(z);
    started_ = true;
  }
  void update(double dtheta, double dphi, const Eigen::VectorXf& z) {
    requireStarted("update");
    filter_->update(dtheta, dphi, z);
  }
  active::PlannedAction plan(const Viewpoint& current) {
    requireStarted("plan");
    return planner_->plan(*filter_, current, region_);
  }
  Eigen::VectorXd probabilities() const { return filter_->objectProbabilities(); }
  double entropy() const { return filter_->entropy(); }
  int decision() const { return filter_->mostProbableObject(); }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& o : memory_->objects()) n.push_back(o.name);
    return n;
  }
  const active::RecognitionModel& model() const { return *model_; }

 private:
  void requireStarted(const char* what) const {
    if (!started_)
      throw InvalidArgument(std::string("Recognizer.") + what + ": call start(z) first");
  }
  std::unique_ptr<active::ObjectMemory> memory_;
  ViewRegion region_;
  std::unique_ptr<active::RecognitionModel> model_;
  std::unique_ptr<active::ParticleFilter> filter_;
  std::unique_ptr<active::ActionPlanner> planner_;
  bool started_ = false;
};

}  // namespace

void bindActive(py::module_ m) {
  py::class_<Viewpoint>(m, "Viewpoint", "A viewpoint on the object's view sphere [rad].")
      .def(py::init<double, double>(), py::arg("theta") = 0.0, py::arg("phi") = 0.0)
      .def_readwrite("theta", &Viewpoint::theta, "elevation from the hand's z axis [rad]")
      .def_readwrite("phi", &Viewpoint::phi, "azimuth about the hand's z axis [rad]")
      .def("__repr__", [](const Viewpoint& v) {
        return "Viewpoint(theta=" + std::to_string(v.theta) + ", phi=" + std::to_string(v.phi) +
               ")";
      });
  py::class_<ViewRegion>(m, "ViewRegion", "The reachable part of the view sphere [rad].")
      .def(py::init([](double t0, double t1, double p0, double p1) {
             ViewRegion r{t0, t1, p0, p1};
             r.validate();
             return r;
           }),
           py::arg("theta_min") = ViewRegion{}.theta_min,
           py::arg("theta_max") = ViewRegion{}.theta_max, py::arg("phi_min") = ViewRegion{}.phi_min,
           py::arg("phi_max") = ViewRegion{}.phi_max)
      .def_readwrite("theta_min", &ViewRegion::theta_min)
      .def_readwrite("theta_max", &ViewRegion::theta_max)
      .def_readwrite("phi_min", &ViewRegion::phi_min)
      .def_readwrite("phi_max", &ViewRegion::phi_max)
      .def("contains", &ViewRegion::contains);

  py::class_<InHandEnvironment, PyEnvironment>(
      m, "Environment",
      "Base class of an in-hand environment written in Python (your robot): implement "
      "object_count(), reset(object, seed), measured_viewpoint() -> Viewpoint or (theta, phi), "
      "observe() -> 1-D float array, move_to(viewpoint), reachable() -> ViewRegion; optionally "
      "joints(), joint_min(), joint_max() -> 1-D arrays [rad] and move_joints(q) (joint-space "
      "methods; without them the joints are unknown (empty)).")
      .def(py::init<>());

  py::class_<active::SimInHandEnvironment, InHandEnvironment>(
      m, "SimEnvironment",
      "The rendered in-hand environment: the simulated iCub holds an object of a set, the "
      "observation is the a*b* histogram of the segmented object pixels (sec. 3.2).")
      .def(py::init([](const std::string& set, bool segment, double encoder_noise_deg, int objects,
                       const std::optional<ViewRegion>& region) {
             active::SimEnvironmentOptions o;
             o.segment = segment;
             o.encoder_noise_deg = encoder_noise_deg;
             o.region = region.value_or(active::defaultRegionOfSet(set));
             o.validate();
             if (objects < 0) throw InvalidArgument("objects: must be >= 0 (0 = all of the set)");
             sim::ObjectSet s = sim::loadInHandSet(set);
             if (objects > 0 && static_cast<std::size_t>(objects) < s.objects.size())
               s.objects.resize(static_cast<std::size_t>(objects));
             py::gil_scoped_release unlocked;
             return std::make_unique<active::SimInHandEnvironment>(std::move(s), o);
           }),
           py::arg("set") = "office8", py::arg("segment") = true,
           py::arg("encoder_noise_deg") = 0.5, py::arg("objects") = 0,
           py::arg("region") = py::none(),
           "The rig holding the objects of `set` (the first `objects` of them, 0 = all; as `mop "
           "active --world sim --set SET --objects N`), reaching `region` (None = the set's "
           "default, as the CLI's).")
      .def("object_count", &active::SimInHandEnvironment::objectCount)
      .def("object_names", &active::SimInHandEnvironment::objectNames)
      .def("reset", &active::SimInHandEnvironment::reset, py::arg("object"), py::arg("seed"),
           py::call_guard<py::gil_scoped_release>())
      .def("measured_viewpoint", &active::SimInHandEnvironment::measuredViewpoint)
      .def("true_viewpoint", &active::SimInHandEnvironment::trueViewpoint)
      .def("observe",
           [](active::SimInHandEnvironment& e) {
             Eigen::VectorXf z;
             {
               py::gil_scoped_release unlocked;
               z = e.observe();
             }
             return vectorToArray(z);
           })
      .def("move_to", &active::SimInHandEnvironment::moveTo, py::arg("target"),
           py::call_guard<py::gil_scoped_release>())
      .def("reachable", &active::SimInHandEnvironment::reachable)
      .def("joints",
           [](const active::SimInHandEnvironment& e) { return vectorToArray(e.joints()); })
      .def(
          "move_joints",
          [](active::SimInHandEnvironment& e, const py::object& q) {
            e.moveJoints(vectorXdFromArray(q, "q"));
          },
          py::arg("q"))
      .def("last_image",
           [](const active::SimInHandEnvironment& e) {
             const cv::Mat img = e.lastImage();
             return img.empty() ? py::object(py::none()) : py::object(colorToArray(img));
           })
      .def(
          "last_mask",
          [](const active::SimInHandEnvironment& e) {
            const cv::Mat m = e.lastMask();
            return m.empty() ? py::object(py::none()) : py::object(matToArray(m));
          },
          "The object mask of the last observation (uint8 [H, W], 255 = object), or None.")
      .def("object_offset", &active::SimInHandEnvironment::objectOffset,
           "Distance from the palm to the held object's centre along the hand's z axis [m].");

  py::class_<active::ObjectMemory>(m, "ObjectMemory", "Learned keyframes of every object.")
      .def_static("load", &active::ObjectMemory::load, py::arg("path"))
      .def("save", &active::ObjectMemory::save, py::arg("path"))
      .def_property_readonly("names",
                             [](const active::ObjectMemory& mem) {
                               std::vector<std::string> n;
                               for (const auto& o : mem.objects()) n.push_back(o.name);
                               return n;
                             })
      .def_property_readonly("keyframes", &active::ObjectMemory::keyframeCount)
      .def("__len__", &active::ObjectMemory::size);

  m.def(
      "learn",
      [](const py::object& env, const std::vector<std::string>& names, int views, double threshold,
         const ViewRegion& region, std::uint64_t seed) {
        active::LearningOptions o;
        o.views = views;
        o.keyframe_threshold = threshold;
        o.exploration.region = region;
        o.seed = seed;
        o.validate();
        const auto ft = factoryOf(env);
        ProgressOptions quiet;
        quiet.quiet = true;
        return withThreads(ft.second,
                           [&] { return active::learnObjects(ft.first, names, o, quiet); });
      },
      py::arg("env"), py::arg("names"), py::arg("views") = active::LearningOptions{}.views,
      py::arg("keyframe_threshold") = active::LearningOptions{}.keyframe_threshold,
      py::arg("region") = ViewRegion{}, py::arg("seed") = active::LearningOptions{}.seed,
      "Learns every object by exploring its view sphere (sec. 3.2.2): env is an Environment "
      "(one thread) or a callable returning a new one per worker thread; names: one per object.");

  py::class_<Recognizer>(m, "Recognizer",
                         "One recognition in steps: the particle filter (sec. 3.5.1) over a "
                         "learned memory and the next-best-view planner (sec. 3.5.2).")
      .def(py::init([](const active::ObjectMemory& memory, const ViewRegion& region,
                       int particles_per_object, std::uint64_t seed, const std::string& criterion) {
             active::ParticleFilterOptions f;
             f.particles_per_object = particles_per_object;
             f.seed = seed;
             f.validate();
             active::ActionPlannerOptions p;
             if (criterion == "entropy")
               p.criterion = active::PlanningCriterion::kExpectedEntropy;
             else if (criterion == "variance")
               p.criterion = active::PlanningCriterion::kVariance;
             else if (criterion == "random")
               p.criterion = active::PlanningCriterion::kRandom;
             else
               throw InvalidArgument("criterion: expected entropy, variance or random, got " +
                                     criterion);
             p.seed = seed + 6;
             p.validate();
             py::gil_scoped_release unlocked;
             return std::make_unique<Recognizer>(memory, region, f, p);
           }),
           py::arg("memory"), py::arg("region") = ViewRegion{},
           py::arg("particles_per_object") = active::ParticleFilterOptions{}.particles_per_object,
           py::arg("seed") = 1, py::arg("criterion") = "entropy")
      .def(
          "start", [](Recognizer& r, const py::object& z) { r.start(vectorFromArray(z, "z")); },
          py::arg("z"), "Initialises the filter on the first observation (Eq. 19).")
      .def(
          "update",
          [](Recognizer& r, double dtheta, double dphi, const py::object& z) {
            const Eigen::VectorXf v = vectorFromArray(z, "z");
            py::gil_scoped_release unlocked;
            r.update(dtheta, dphi, v);
          },
          py::arg("dtheta"), py::arg("dphi"), py::arg("z"),
          "One filter step: the action taken (measured viewpoint change [rad]) and the new "
          "observation (Eq. 20-22).")
      .def(
          "plan",
          [](Recognizer& r, const py::object& current) {
            const Viewpoint v = viewpointFrom(current, "current");
            active::PlannedAction a;
            {
              py::gil_scoped_release unlocked;
              a = r.plan(v);
            }
            return py::dict(py::arg("target") = a.target, py::arg("dtheta") = a.dtheta,
                            py::arg("dphi") = a.dphi, py::arg("utility") = a.utility);
          },
          py::arg("current"),
          "The next viewpoint to move to (Eq. 29): dict(target, dtheta, dphi, utility).")
      .def_property_readonly("probabilities",
                             [](const Recognizer& r) { return vectorToArray(r.probabilities()); })
      .def_property_readonly("entropy", &Recognizer::entropy)
      .def_property_readonly("decision", &Recognizer::decision)
      .def_property_readonly("names", &Recognizer::names);

  m.def("derive_seed", &deriveSeed, py::arg("seed"), py::arg("stream"),
        "The library's independent seed streams (runTrial puts the object into the hand with "
        "derive_seed(seed, 1)).");

  m.def(
      "run_trial",
      [](const Recognizer& r, const py::object& env, int object, int iterations, bool planned,
         std::uint64_t seed) {
        active::TrialOptions o;
        o.iterations = iterations;
        o.planned = planned;
        std::unique_ptr<InHandEnvironment> e = factoryOf(env).first();
        active::TrialResult t;
        {
          py::gil_scoped_release unlocked;
          t = active::runTrial(r.model(), *e, object, o, seed);
        }
        py::list steps;
        for (const auto& s : t.steps)
          steps.append(py::dict(py::arg("viewpoint") = s.viewpoint,
                                py::arg("probabilities") = vectorToArray(s.probabilities),
                                py::arg("entropy") = s.entropy, py::arg("decision") = s.decision));
        {
          py::gil_scoped_release unlocked;
          e.reset();
        }
        return steps;
      },
      py::arg("recognizer"), py::arg("env"), py::arg("object"), py::arg("iterations") = 15,
      py::arg("planned") = true, py::arg("seed") = 1,
      "A whole recognition trial (runTrial) of object `object` held in env, with the "
      "recognizer's memory: list of steps dict(viewpoint, probabilities, entropy, decision).");
}

}  // namespace mop::python
