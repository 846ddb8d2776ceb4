// `mop report` on the real outputs of `mop experiment active|vtm --quick` (box world), and its
// errors: empty folder, malformed file, usage.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mop/active/experiment.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::test::runMop;

namespace {
bool haveMatplotlib() {
  return fs::exists("/usr/bin/python3") &&
         std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}
}  // namespace

TEST(ReportCli, ReportOfQuickExperimentOutputs) {
  if (!haveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 with matplotlib not found";
  mop::TempDir dir;
  auto r = runMop("--quiet experiment active --quick --objects 4 --out " + dir.path() + "/active");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runMop("--quiet experiment vtm --quick --objects 4 --out " + dir.path() + "/vtm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    // By default the box world's thresholds as they are, recorded in vtm.json.
    const mop::Json v = mop::readJsonFile(dir.path() + "/vtm/vtm.json");
    EXPECT_DOUBLE_EQ(v["match_threshold"].get<double>(), mop::active::VtmOptions{}.match_threshold);
    EXPECT_DOUBLE_EQ(v["verify_threshold"].get<double>(),
                     mop::active::VtmOptions{}.verify_threshold);
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runMop("--quiet report " + dir.path() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::Json j = mop::Json::parse(r.out);
  EXPECT_EQ(j["format"], "mop-report");
  ASSERT_EQ(j["sections"].size(), 2u);
  const std::string out = dir.path() + "/report";
  EXPECT_EQ(j["html"], fs::path(out + "/report.html").lexically_normal().string());
  // The counts at the top are those of the index and of the files written.
  std::size_t figures = 0, tables = 0;
  for (const auto& s : j["sections"]) {
    figures += s["figures"].size();
    tables += s["tables"].size();
  }
  EXPECT_EQ(j["figures"].get<std::size_t>(), figures);
  EXPECT_EQ(j["tables"].get<std::size_t>(), tables);
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(out + "/figures"))
    pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, figures);
  const std::string html = mop::readTextFile(out + "/report.html");
  for (const char* id : {"active_accuracy", "active_entropy", "vtm_confusion_p0",
                         "vtm_confusion_p30", "vtm_accuracy_vs_rotation"}) {
    const std::string png = out + "/figures/" + id + ".png";
    const cv::Mat img = cv::imread(png);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_GT(img.cols, 300);
    EXPECT_NE(html.find(std::string("figures/") + id + ".png"), std::string::npos) << id;
  }
  // The accuracy the experiment wrote is in the table.
  const mop::Json active = mop::readJsonFile(dir.path() + "/active/active.json");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", active["conditions"][0]["accuracy"].back().get<double>());
  EXPECT_NE(html.find(std::string("<td>") + buf + "</td>"), std::string::npos) << buf;
  // Running it again replaces the report (and does not read it as input).
  r = runMop("--quiet report " + dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(ReportCli, ErrorsAndUsage) {
  mop::TempDir dir;
  auto r = runMop("report " + dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no experiment output"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/report"));
  fs::create_directories(dir.path() + "/seg");
  mop::writeTextAtomic(dir.path() + "/seg/segmentation_inhand.json",
                       "{\"experiment\": \"segmentation\", ");
  r = runMop("report " + dir.path() + " --out " + dir.path() + "/rep");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("segmentation_inhand.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/rep"));
  r = runMop("report --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("report.html"), std::string::npos);
  EXPECT_EQ(runMop("report").exit_code, 2);
  EXPECT_EQ(runMop("report " + dir.path() + " --dpi 1").exit_code, 2);
}
