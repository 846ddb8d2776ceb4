// apps/mop/bind_options.hpp: CLI11 flags from the options structs' own field descriptions.

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "bind_options.hpp"
#include "demo_options.hpp"
#include "mop/active/recognizer_settings.hpp"
#include "mop/active/segmentation_source.hpp"
#include "mop/active/speed.hpp"
#include "mop/active/world.hpp"
#include "mop/bench/render_bench.hpp"
#include "mop/classify/dataset_views.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/classify/train_model.hpp"
#include "mop/core/error.hpp"
#include "mop/fusion/fused_view_file.hpp"
#include "mop/segment/inhand_experiment.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/sim/inhand_dataset.hpp"
#include "mop/sim/turntable.hpp"
#include "mop/sim/turntable_set.hpp"

namespace {

using Demo = mop::test::DemoOptions;
using mop::test::Shape;

// Parses `args` (without the program name) into a fresh app bound to `d`.
void parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());
  app.parse(args);
}

TEST(BindOptions, EveryDescribedFieldIsAFlagWithItsHelpAndDefault) {
  Demo d;
  CLI::App app;
  const auto bound = mop::cli::bindOptions(&app, d);
  ASSERT_EQ(bound.flags.size(), mop::options::fieldsOf<Demo>().size());
  for (const auto& f : mop::options::fieldsOf<Demo>()) {
    const CLI::Option* o = app.get_option(f.longFlag());
    ASSERT_NE(o, nullptr) << f.flag;
    EXPECT_EQ(o->get_description(), f.help);
  }
  const std::string help = app.help();
  EXPECT_NE(help.find("INT:INT in [1 - 3600]=36"), std::string::npos) << help;
  EXPECT_NE(help.find("FLOAT in [0.02 - 4]=1"), std::string::npos) << help;
  EXPECT_NE(help.find("{box,cylinder}=cylinder"), std::string::npos) << help;
  EXPECT_NE(help.find("=box"), std::string::npos) << help;
  EXPECT_NE(help.find(">= 100=200"), std::string::npos) << help;
  EXPECT_NE(help.find("-n,--views"), std::string::npos) << help;
}

TEST(BindOptions, FlagsSetTheFieldsThemselves) {
  Demo d;
  CLI::App app;
  const auto bound = mop::cli::bindOptions(&app, d);
  parse(app, {"-n", "4", "--mono", "--shape", "box", "--samples", "150", "--offsets", "5", "6",
              "--world", "sim"});
  EXPECT_EQ(d.views, 4);
  EXPECT_TRUE(d.mono);
  EXPECT_EQ(d.shape, Shape::kBox);
  EXPECT_EQ(d.samples, 150u);
  EXPECT_EQ(d.offsets, (std::vector<double>{5, 6}));
  EXPECT_EQ(d.world, "sim");
  EXPECT_DOUBLE_EQ(d.scale, 1.0);  // not given: the default stays
  EXPECT_TRUE(bound.given("views"));
  EXPECT_TRUE(bound.given("--mono"));
  EXPECT_FALSE(bound.given("scale"));
}

TEST(BindOptions, AValueOutsideTheRangeOrChoicesIsAnErrorNamingTheFlag) {
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--views", "0"},
                                              {"--scale", "5"},
                                              {"--world", "moon"},
                                              {"--shape", "sphere"},
                                              {"--samples", "99"},
                                              {"--views", "x"}}) {
    Demo d;
    CLI::App app;
    mop::cli::bindOptions(&app, d);
    try {
      parse(app, bad);
      ADD_FAILURE() << bad[0] << " " << bad[1] << " passed";
    } catch (const CLI::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(bad[0]), std::string::npos) << e.what();
    }
  }
}

TEST(BindOptions, SkippedFieldsAreLeftOut) {
  Demo d;
  CLI::App app;
  const auto bound = mop::cli::bindOptions(&app, d, {"scale", "shape"});
  EXPECT_EQ(bound.flags[1], nullptr);
  EXPECT_EQ(bound.flags[4], nullptr);
  EXPECT_THROW(app.get_option("--scale"), CLI::OptionNotFound);
  EXPECT_NE(app.get_option("--views"), nullptr);
}

// --extended in `mop experiment segmentation`: the flags given apply over another base.
TEST(BindOptions, CopyGivenPutsOnlyTheGivenFlagsOnAnotherBase) {
  Demo d;
  CLI::App app;
  const auto bound = mop::cli::bindOptions(&app, d);
  parse(app, {"--views", "36", "--mono"});  // --views given with its default value
  Demo base;
  base.views = 10;
  base.scale = 2.0;
  base.world = "sim";
  bound.copyGiven(d, base);
  EXPECT_EQ(base.views, 36);  // given
  EXPECT_TRUE(base.mono);     // given
  EXPECT_DOUBLE_EQ(base.scale, 2.0);
  EXPECT_EQ(base.world, "sim");
}

// The library's own descriptions: each binds without a clash, every field gets its flag, and
// each struct's defaults lie within its described ranges and choices.
template <class T>
void expectBindsCleanly(const char* name) {
  T o{};
  CLI::App app;
  mop::cli::BoundOptions<T> bound;
  ASSERT_NO_THROW(bound = mop::cli::bindOptions(&app, o)) << name;
  const auto fields = mop::options::fieldsOf<T>();
  EXPECT_FALSE(fields.empty()) << name;
  EXPECT_EQ(bound.flags.size(), fields.size()) << name;
  for (const auto& f : fields) {
    EXPECT_FALSE(f.help.empty()) << name << " " << f.flag;
    EXPECT_NO_THROW(app.get_option(f.longFlag())) << name << " " << f.flag;
  }
  EXPECT_NO_THROW(mop::options::checkFields(o)) << name;
  EXPECT_NO_THROW(parse(app, {})) << name;  // the defaults pass the flags' own checks
}

TEST(BindOptions, TheLibrarysDescribedOptionsBindCleanly) {
  expectBindsCleanly<mop::active::WorldOptions>("WorldOptions");
  expectBindsCleanly<mop::active::RecognizerSettings>("RecognizerSettings");
  expectBindsCleanly<mop::active::RigInHandSourceOptions>("RigInHandSourceOptions");
  expectBindsCleanly<mop::segment::InHandSegmenterOptions>("InHandSegmenterOptions");
  expectBindsCleanly<mop::segment::InHandExperimentOptions>("InHandExperimentOptions");
  expectBindsCleanly<mop::sim::TurntableRigOptions>("TurntableRigOptions");
  expectBindsCleanly<mop::sim::TurntableSetOptions>("TurntableSetOptions");
  expectBindsCleanly<mop::classify::TrainModelOptions>("TrainModelOptions");
  expectBindsCleanly<mop::classify::ProtocolOptions>("ProtocolOptions");
  expectBindsCleanly<mop::classify::DatasetViewOptions>("DatasetViewOptions");
  expectBindsCleanly<mop::active::SpeedOptions>("SpeedOptions");
  expectBindsCleanly<mop::sim::InHandDatasetOptions>("InHandDatasetOptions");
  expectBindsCleanly<mop::sim::RenderBenchOptions>("RenderBenchOptions");
}

}  // namespace

// `mop fuse`'s inputs are required: binding them asks for them, checkFields names the first.
TEST(BindOptions, RequiredFieldsMustBeGiven) {
  mop::fusion::FuseFilesOptions o;
  CLI::App app;
  const auto bound = mop::cli::bindOptions(&app, o);
  EXPECT_EQ(bound.flags.size(), mop::options::fieldsOf<mop::fusion::FuseFilesOptions>().size());
  try {
    parse(app, {"--depth", "d.png"});
    ADD_FAILURE() << "parsed without --color";
  } catch (const CLI::RequiredError& e) {
    EXPECT_NE(std::string(e.what()).find("--color"), std::string::npos) << e.what();
  }
  try {
    mop::options::checkFields(o);
    ADD_FAILURE() << "checkFields passed without --color";
  } catch (const mop::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "--color is required");
  }
  CLI::App app2;
  mop::fusion::FuseFilesOptions given;
  mop::cli::bindOptions(&app2, given);
  parse(app2, {"--color", "c.png", "--depth", "d.png", "--calibration", "cal.json", "--upsample",
               "2", "--depth-scale", "0.5"});
  EXPECT_EQ(given.fusion.upsample_factor, 2);
  EXPECT_DOUBLE_EQ(given.depth_scale, 0.5);
  EXPECT_NO_THROW(mop::options::checkFields(given));
  CLI::App app3;
  mop::fusion::FuseFilesOptions zero;
  mop::cli::bindOptions(&app3, zero);
  EXPECT_THROW(
      parse(app3, {"--color", "c", "--depth", "d", "--calibration", "k", "--depth-scale", "0"}),
      CLI::ValidationError);  // positive()
}
