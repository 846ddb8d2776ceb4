// Experiment outputs read by `mop report DIR` (categorization.json, summary.json, confusion.json,
// roc.json, curve_*.json, active.json, rotation.json, vtm.json, segmentation_inhand.json,
// *_scene.json, eval-seg output, CSV twins, PNGs) as a bundle: mop::report::collectReport and
// renderHtml (the plotting runs Python on the collected data and is not fuzzed).
#include "fuzz_support.hpp"
#include "mop/report/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = mop::fuzz::inputAsBundle(data, size);
  mop::fuzz::expectCleanRejection([&] {
    const mop::report::Report r = mop::report::collectReport(dir);
    (void)mop::report::renderHtml(r);
    (void)r.toJson();
  });
  return 0;
}
