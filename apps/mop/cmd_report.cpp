// mop report DIR [--out OUTDIR] [--page PAGE] [--json]: figures + report.html from experiment
// outputs (mop::report; docs/report.md).

#include <filesystem>
#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/report/report.hpp"

namespace mop::cli {

void registerReportCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "report");
  struct Args {
    std::string dir, out, page;
    bool json = false;
    report::ReportOptions options;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DIR", a->dir, "folder with experiment outputs (searched with its subfolders)")
      ->required();
  cmd->add_option("--out", a->out,
                  "report folder (default DIR/report); replaced only if it holds a mop report");
  bindOptions(cmd, a->options);
  cmd->add_option("--page", a->page,
                  "also write the report's page here (e.g. DIR/report.html), its figures linked "
                  "into the report folder");
  cmd->add_flag("--json", a->json,
                "print {\"figures\": n, \"tables\": n, \"html\": path} and the report index "
                "(report.json) on stdout");
  cmd->callback([a, &g]() {
    if (!std::filesystem::is_directory(a->dir)) throw IoError(a->dir, "not a directory");
    const std::string out =
        a->out.empty() ? (std::filesystem::path(a->dir) / "report").string() : a->out;
    if (!g.quiet) std::cerr << "mop report: reading " << a->dir << ", rendering figures ...\n";
    const report::Report r = report::writeReport(a->dir, out, a->options);
    if (!a->page.empty()) report::writeReportPage(r, out, a->page);
    std::size_t figures = 0, tables = 0;
    for (const auto& s : r.sections) {
      figures += s.figures.size();
      tables += s.tables.size();
    }
    if (a->json) {
      Json j = r.toJson();
      j["out"] = std::filesystem::absolute(out).lexically_normal().string();
      j["html"] = (std::filesystem::absolute(out).lexically_normal() / "report.html").string();
      j["figures"] = figures;
      j["tables"] = tables;
      printJson(j);
    } else {
      std::cout << r.sections.size() << " experiment output(s), " << figures << " figures, "
                << tables << " tables -> " << (std::filesystem::path(out) / "report.html").string()
                << "\n";
    }
  });
}

}  // namespace mop::cli
