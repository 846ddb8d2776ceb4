// report.html: one self-contained page (inline CSS, no scripts), figures as figures/<id>.png.

#include <chrono>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "mop/core/files.hpp"
#include "mop/core/version.hpp"
#include "mop/report/report.hpp"

namespace mop::report {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// `code` spans for text between backticks.
std::string escCode(const std::string& s) {
  std::string o;
  bool in = false;
  std::string cur;
  for (char c : s) {
    if (c == '`') {
      o += in ? "<code>" + esc(cur) + "</code>" : esc(cur);
      cur.clear();
      in = !in;
    } else {
      cur += c;
    }
  }
  o += in ? esc("`" + cur) : esc(cur);
  return o;
}

std::string joinSources(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + std::string("<code>") + esc(x) + "</code>";
  return s;
}

std::string nowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

const char* kStyle = R"CSS(
body { font-family: sans-serif; max-width: 1400px; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; } h3 { margin-top: 1.5em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
td.best { background: #b7e1a1; } td.second { background: #fff2a8; } td.worst { background: #f4b6b6; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; max-width: 1000px; }
.thesis { font-weight: bold; color: #7a2e00; } .skipped { color: #8a5a00; }
.prov { font-size: 0.9em; color: #444; } code { background: #f4f4f4; padding: 0 2px; }
)CSS";

}  // namespace

std::string renderHtml(const Report& r, const std::string& asset_prefix) {
  const std::string pre = esc(asset_prefix);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>mop report: "
    << esc(r.input_dir) << "</title>\n<style>" << kStyle << "</style></head><body>\n";
  h << "<h1>mop report</h1>\n<p>Experiment outputs in <code>" << esc(r.input_dir)
    << "</code>; generated " << nowUtc() << " by <code>mop report</code> (mop "
    << esc(versionString())
    << "). Figures are PNGs in <code>figures/</code>; the data each one is drawn from is in "
       "<code>data/&lt;id&gt;.json</code> (re-render all with <code>/usr/bin/python3 data/plot.py "
       "data/figures.json .</code>); <code>report.json</code> indexes everything.</p>\n";

  h << "<h2>Contents</h2>\n<ul>\n";
  for (std::size_t i = 0; i < r.sections.size(); ++i)
    h << "<li><a href=\"#s" << i << "\">" << esc(r.sections[i].title) << "</a> ("
      << r.sections[i].figures.size() << " figures, " << r.sections[i].tables.size()
      << " tables)</li>\n";
  h << "<li><a href=\"#coverage\">Thesis figures and tables: where they are</a></li>\n";
  if (!r.skipped.empty()) h << "<li><a href=\"#files\">Files not used</a></li>\n";
  h << "</ul>\n";

  for (std::size_t i = 0; i < r.sections.size(); ++i) {
    const Section& s = r.sections[i];
    h << "<h2 id=\"s" << i << "\">" << esc(s.title) << "</h2>\n<ul class=\"prov\">\n";
    for (const auto& p : s.provenance) h << "<li>" << escCode(p) << "</li>\n";
    h << "</ul>\n";
    for (const auto& t : s.tables) {
      h << "<h3 id=\"" << esc(t.id) << "\">";
      if (!t.thesis.empty()) h << "<span class=\"thesis\">" << esc(t.thesis) << ":</span> ";
      h << esc(t.title) << "</h3>\n";
      if (!t.caption.empty()) h << "<p class=\"prov\">" << escCode(t.caption) << "</p>\n";
      h << "<table><tr>";
      for (const auto& c : t.header) h << "<th>" << esc(c) << "</th>";
      h << "</tr>\n";
      for (std::size_t ri = 0; ri < t.rows.size(); ++ri) {
        h << "<tr>";
        for (std::size_t ci = 0; ci < t.rows[ri].size(); ++ci) {
          std::string cls;
          if (ri < t.marks.size() && ci < t.marks[ri].size()) cls = t.marks[ri][ci];
          h << (cls.empty() ? "<td>" : "<td class=\"" + cls + "\">") << esc(t.rows[ri][ci])
            << "</td>";
        }
        h << "</tr>\n";
      }
      h << "</table>\n<p class=\"prov\">Data: " << joinSources(t.sources) << ", written by <code>"
        << esc(t.command) << "</code>.</p>\n";
    }
    for (const auto& f : s.figures) {
      h << "<figure id=\"" << esc(f.id) << "\"><img src=\"" << pre << "figures/" << esc(f.id)
        << ".png\" alt=\"" << esc(f.title) << "\">\n<figcaption>";
      if (!f.thesis.empty())
        h << "<span class=\"thesis\">Thesis " << esc(f.thesis) << " counterpart.</span> ";
      else
        h << "<span class=\"thesis\">No thesis figure.</span> ";
      h << "<b>" << esc(f.title) << ".</b> " << escCode(f.caption)
        << "<br>Data: " << joinSources(f.sources) << ", written by <code>" << esc(f.command)
        << "</code>";
      if (!f.spec.is_null())
        h << "; plotting data: <a href=\"" << pre << "data/" << esc(f.id) << ".json\">data/"
          << esc(f.id) << ".json</a>";
      h << ".</figcaption></figure>\n";
    }
    if (!s.skipped.empty()) {
      h << "<ul>\n";
      for (const auto& k : s.skipped) h << "<li class=\"skipped\">skipped: " << esc(k) << "</li>\n";
      h << "</ul>\n";
    }
  }

  h << "<h2 id=\"coverage\">Thesis figures and tables: where they "
       "are</h2>\n<table><tr><th>thesis</th>"
       "<th>content</th><th>in this report</th><th>command that makes the data</th></tr>\n";
  for (const auto& c : r.coverage) {
    h << "<tr><td>" << esc(c.ref) << "</td><td>" << esc(c.description) << "</td><td>";
    if (c.shown_by.empty()) h << "<span class=\"skipped\">not in these outputs</span>";
    for (std::size_t k = 0; k < c.shown_by.size(); ++k)
      h << (k ? ", " : "") << "<a href=\"#" << esc(c.shown_by[k]) << "\">" << esc(c.shown_by[k])
        << "</a>";
    h << "</td><td><code>" << esc(c.command) << "</code></td></tr>\n";
  }
  h << "</table>\n";
  if (!r.skipped.empty()) {
    h << "<h2 id=\"files\">Files not used</h2>\n<ul>\n";
    for (const auto& k : r.skipped) h << "<li class=\"skipped\">" << esc(k) << "</li>\n";
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

void writeReportPage(const Report& report, const std::string& out_dir,
                     const std::string& page_path) {
  namespace fs = std::filesystem;
  const fs::path page = fs::absolute(page_path).lexically_normal();
  const fs::path out = fs::absolute(out_dir).lexically_normal();
  std::string prefix = out.lexically_relative(page.parent_path()).generic_string();
  if (prefix.empty() || prefix == ".")
    prefix.clear();
  else
    prefix += "/";
  writeTextAtomic(page.string(), renderHtml(report, prefix));
}

}  // namespace mop::report
