// walkrun report DIR: DIR/report.html and DIR/report.pdf from what plan, verify and scale wrote (report.h).
#include "walkrun/core/provenance.h"
#include "walkrun/reports/report.h"

#include <plstream.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fmt/core.h>
#include <fstream>
#include <map>
#include <cctype>
#include <sstream>

#include "figures.h"
#include "report_data.h"
#include "walkrun/io/plan_writer.h"


namespace walkrun {

namespace fs = std::filesystem;
using report::Figure;
using report::Frame;
using report::Note;
using report::ReportData;
using report::Snapshot;
using report::Table;

namespace {

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
}

/// Shrinks an svgcairo document: every distinct `style` attribute becomes a class (cairo repeats a ~180-byte
/// style on each of thousands of paths), and path coordinates keep one decimal (0.1 pt).
std::string compact_svg(const std::string& svg, const std::string& prefix) {
  std::string out, css;
  out.reserve(svg.size() / 2);
  std::map<std::string, std::string> classes;
  std::size_t i = 0;
  const std::string style_key = "style=\"", d_key = " d=\"";
  while (i < svg.size()) {
    if (svg.compare(i, style_key.size(), style_key) == 0 && i > 0 && svg[i - 1] == ' ') {
      const std::size_t e = svg.find('"', i + style_key.size());
      const std::string st = svg.substr(i + style_key.size(), e - i - style_key.size());
      auto [it, added] = classes.try_emplace(st, prefix + "s" + std::to_string(classes.size()));
      if (added) css += "." + it->second + "{" + st + "}\n";
      out += "class=\"" + it->second + "\"";
      i = e + 1;
    } else if (svg.compare(i, d_key.size(), d_key) == 0) {
      const std::size_t e = svg.find('"', i + d_key.size());
      out += d_key;
      for (std::size_t k = i + d_key.size(); k < e; ++k) {
        const char c = svg[k];
        out += c;
        if (c == '.') {  // keep one decimal, rounded
          std::size_t m = k + 1;
          while (m < e && std::isdigit(static_cast<unsigned char>(svg[m]))) ++m;
          if (m > k + 1) {
            const double frac = std::stod("0" + svg.substr(k, m - k));
            int digit = static_cast<int>(std::lround(frac * 10.0));
            if (digit >= 10) digit = 9;  // ≤ 0.05 pt off; no carry into the integer part
            out += static_cast<char>('0' + digit);
          }
          k = m - 1;
        }
      }
      out += '"';
      i = e + 1;
    } else {
      out += svg[i++];
    }
  }
  if (const auto p = out.find('>', out.find("<svg")); p != std::string::npos && !css.empty())
    out.insert(p + 1, "\n<style>\n" + css + "</style>");
  return out;
}

/// An svgcairo document made fit to be inlined next to others: no XML declaration, ids unique to the figure,
/// scaled to the page width, compacted.
std::string inline_svg(std::string svg, const std::string& prefix) {
  if (const auto p = svg.find("<svg"); p != std::string::npos) svg.erase(0, p);
  svg = compact_svg(svg, prefix);
  replace_all(svg, "id=\"", "id=\"" + prefix);
  replace_all(svg, "href=\"#", "href=\"#" + prefix);
  replace_all(svg, "url(#", "url(#" + prefix);
  const auto end = svg.find('>');
  const auto w = svg.find(" width=\""), h = svg.find(" height=\"");
  if (w != std::string::npos && h != std::string::npos && w < end && h < end) {
    const auto we = svg.find('"', w + 8);
    svg.erase(w, we + 1 - w);
    const auto h2 = svg.find(" height=\"");
    const auto he = svg.find('"', h2 + 9);
    svg.erase(h2, he + 1 - h2);
    svg.insert(4, " role=\"img\" style=\"width:100%;height:auto;display:block\"");
  }
  return svg;
}

std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

struct Header {
  std::string title, scenario, version, date, sources, verdict;  // verdict: PASS, FAIL or "" (not verified)
  std::string sim_verdict, sim_text;                             // PASS, FAIL or "" (no simulation)
  std::vector<std::string> failures;
};

/// Report order: per section, its statements, summary tables, figures, the other tables, then snapshots.
struct Block {
  const Figure* figure = nullptr;
  const Table* table = nullptr;
  const Note* note = nullptr;
  const Snapshot* snapshot = nullptr;
  std::string section;
};

bool leads(const Table& t) { return t.id.find("summary") != std::string::npos || t.id == "sim-tracking"; }

std::vector<Block> layout(const std::vector<Figure>& figs, const std::vector<Table>& tables,
                          const std::vector<Note>& notes, const std::vector<Snapshot>& snaps) {
  std::vector<Block> out;
  for (const char* sec : {"Scenario", "Plan", "Global system", "Verification", "Simulation", "Robustness", "Torque study", "Scaling"}) {
    for (const Note& n : notes)
      if (n.section == sec) out.push_back({nullptr, nullptr, &n, nullptr, sec});
    for (const Table& t : tables)
      if (t.section == sec && leads(t)) out.push_back({nullptr, &t, nullptr, nullptr, sec});
    for (const Figure& f : figs)
      if (f.section == sec) out.push_back({&f, nullptr, nullptr, nullptr, sec});
    for (const Table& t : tables)
      if (t.section == sec && !leads(t)) out.push_back({nullptr, &t, nullptr, nullptr, sec});
    if (std::string(sec) == "Simulation")
      for (const Snapshot& s : snaps)
        if (!s.png.empty()) out.push_back({nullptr, nullptr, nullptr, &s, sec});
  }
  return out;
}

const std::string& section_of(const Block& b) { return b.section; }

const char* status_class(int s) { return s < 0 ? "FAIL" : s > 0 ? "PASS" : "NONE"; }

// ---------------------------------------------------------------------------------------------------------
// HTML

std::string html_table(const Table& t) {
  std::string h = fmt::format("<section class=\"table\" id=\"{}\"><h3>{}</h3>", t.id, html_escape(t.title));
  if (!t.caption.empty()) h += "<p class=\"caption\">" + html_escape(t.caption) + "</p>";
  h += "<table><thead><tr>";
  for (const auto& c : t.header) h += "<th>" + html_escape(c) + "</th>";
  h += "</tr></thead><tbody>\n";
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const int s = t.status[i];
    h += s < 0 ? "<tr class=\"fail\">" : s > 0 ? "<tr class=\"pass\">" : "<tr>";
    for (const auto& c : t.rows[i]) h += "<td>" + html_escape(c) + "</td>";
    h += "</tr>\n";
  }
  return h + "</tbody></table></section>\n";
}

std::string html_document(const Header& hd, const std::vector<Block>& blocks, const std::vector<std::string>& svgs,
                          const std::vector<Figure>& figs) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + html_escape(hd.title) + "</title>\n";
  h += R"(<style>
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;background:#fff;color:#111;margin:0 auto;max-width:1100px;padding:1em 2em;}
h1{margin-bottom:.2em}h2{border-bottom:1px solid #ccc;margin-top:2em}h3{margin-bottom:.3em}
.verdict{font-size:1.6em;font-weight:bold;padding:.4em .8em;border-radius:6px;display:inline-block;margin:.3em 0}
.verdict.PASS{background:#d4eecd;color:#145214}.verdict.FAIL{background:#f8d0d0;color:#a00000}.verdict.NONE{background:#eee;color:#444}
.note{font-weight:bold;padding:.3em .6em;border-radius:4px;display:inline-block;margin:.3em 0}
.note.PASS{background:#d4eecd;color:#145214}.note.FAIL{background:#f8d0d0;color:#a00000}.note.NONE{background:#f4f4f4;color:#333}
.snapshot{margin:1em 0;border:1px solid #e4e4e4;padding:.5em}.snapshot img{max-width:100%;height:auto;display:block}
.meta td{padding:.1em 1em .1em 0;border:none}
figure{margin:1em 0;border:1px solid #e4e4e4;padding:.5em}figcaption{font-size:.9em;color:#333;margin-top:.3em}
table{border-collapse:collapse;font-size:.8em;margin:.3em 0 1em}th,td{border:1px solid #ccc;padding:.15em .5em;text-align:left;vertical-align:top}
th{background:#f2f2f2}tr.fail td{background:#fde2e2;color:#900;font-weight:bold}.caption{font-size:.9em;color:#333;margin:.2em 0}
ul.failures{color:#a00}nav a{margin-right:1em}
</style></head><body>
)";
  const std::string v = hd.verdict.empty() ? "NONE" : hd.verdict;
  h += "<header><h1>" + html_escape(hd.title) + "</h1>\n";
  h += "<div class=\"verdict " + v + "\" id=\"verdict\">" +
       (hd.verdict.empty() ? std::string("not verified (no verify.json)") : "Verification: " + hd.verdict) + "</div>\n";
  if (!hd.sim_verdict.empty())
    h += "<div class=\"verdict " + hd.sim_verdict + "\" id=\"sim-verdict\">Simulation: " + hd.sim_verdict + " — " +
         html_escape(hd.sim_text) + "</div>\n";
  if (!hd.failures.empty()) {
    h += "<ul class=\"failures\">";
    for (const auto& f : hd.failures) h += "<li>" + html_escape(f) + "</li>";
    h += "</ul>\n";
  }
  h += "<table class=\"meta\"><tr><td>scenario</td><td>" + html_escape(hd.scenario) + "</td></tr><tr><td>walkrun</td><td>" +
       html_escape(hd.version) + "</td></tr><tr><td>date</td><td>" + html_escape(hd.date) + "</td></tr><tr><td>read</td><td>" +
       html_escape(hd.sources) + "</td></tr></table></header>\n<nav>";
  std::string last;
  for (const Block& b : blocks)
    if (section_of(b) != last) {
      last = section_of(b);
      std::string anchor = last;
      replace_all(anchor, " ", "-");
      h += "<a href=\"#sec-" + anchor + "\">" + html_escape(last) + "</a>";
    }
  h += "</nav>\n";
  last.clear();
  for (const Block& b : blocks) {
    if (section_of(b) != last) {
      last = section_of(b);
      std::string anchor = last;
      replace_all(anchor, " ", "-");
      h += "<h2 id=\"sec-" + anchor + "\">" + html_escape(last) + "</h2>\n";
    }
    if (b.note) {
      h += "<p class=\"note " + std::string(status_class(b.note->status)) + "\" id=\"" + b.note->id + "\">" +
           html_escape(b.note->text) + "</p>\n";
    } else if (b.snapshot) {
      const Snapshot& s = *b.snapshot;
      h += fmt::format("<div class=\"snapshot\"><h3>{}</h3><img alt=\"{}\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,",
                       html_escape(s.file), html_escape(s.file), s.shown_width, s.shown_height);
      h += report::base64(s.png) + "\">\n<p class=\"caption\">" + html_escape(s.status) + "</p></div>\n";
    } else if (b.table) {
      h += html_table(*b.table);
    } else {
      const auto i = static_cast<std::size_t>(b.figure - figs.data());
      h += "<figure id=\"" + b.figure->id + "\"><h3>" + html_escape(b.figure->title) + "</h3>\n" + svgs[i] +
           "\n<figcaption>" + html_escape(b.figure->caption) + "</figcaption></figure>\n";
    }
  }
  // Records each figure's rendered size (read by the headless-browser test; harmless otherwise).
  h += R"(<pre id="figure-sizes" style="display:none"></pre>
<pre id="image-sizes" style="display:none"></pre>
<script>(function(){var r=[];document.querySelectorAll('figure').forEach(function(f){var s=f.querySelector('svg');var b=s?s.getBoundingClientRect():{width:0,height:0};r.push(f.id+'='+Math.round(b.width)+'x'+Math.round(b.height));});document.getElementById('figure-sizes').textContent='FIGURES '+r.length+' '+r.join(' ');
var q=[];document.querySelectorAll('.snapshot img').forEach(function(i,k){var b=i.getBoundingClientRect();q.push('image'+k+'='+Math.round(b.width)+'x'+Math.round(b.height)+(i.complete&&i.naturalWidth>0?'':'-broken'));});document.getElementById('image-sizes').textContent='IMAGES '+q.length+' '+q.join(' ');})();</script>
</body></html>
)";
  return h;
}

// ---------------------------------------------------------------------------------------------------------
// PDF (PLplot pdfcairo, A4 landscape)

constexpr double kPageW = 842.0, kPageH = 595.0;

// Snapshots in the HTML: at most this wide (px) and this large (PNG bytes) each; all of report.html stays
// below kHtmlBudget.
constexpr int kSnapshotWidth = 1100;
constexpr std::size_t kSnapshotBytes = 600 * 1024;
constexpr std::size_t kHtmlBudget = 4700 * 1024;

std::size_t u8len(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

/// The byte offset of character n (0-based) of UTF-8 text, or its size when it has at most n characters.
std::size_t u8offset(const std::string& s, std::size_t n) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80 && count++ == n) return i;
  return s.size();
}

std::string u8cut(const std::string& s, std::size_t n) {
  if (u8len(s) <= n) return s;
  std::size_t count = 0, i = 0;
  for (; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
      if (count == n - 1) break;
      ++count;
    }
  }
  return s.substr(0, i) + "…";
}

class PdfWriter {
 public:
  explicit PdfWriter(const std::string& file) {
    p_.sdev("pdfcairo");
    p_.sfnam(file.c_str());
    p_.spage(0, 0, static_cast<PLINT>(kPageW), static_cast<PLINT>(kPageH), 0, 0);
    report::setup_stream(p_);
    p_.init();
  }
  int pages() const { return pages_; }

  void new_page() {
    p_.adv(0);
    ++pages_;
    p_.vpor(0, 1, 0, 1);
    p_.wind(0, 1, 0, 1);
    y_ = 0.95;
  }
  void text(double x, double y, const std::string& s, double mm, int colour = 1, double just = 0.0) {
    p_.schr(mm, 1.0);
    p_.col0(colour);
    p_.ptex(x, y, 1.0, 0.0, just, report::plot_text(s).c_str());
  }
  void header(const Header& hd) {
    new_page();
    text(0.05, 0.92, hd.title, 5.5);
    const std::string v = hd.verdict.empty() ? "not verified (no verify.json)" : "Verification: " + hd.verdict;
    text(0.05, 0.83, v, 7.0, hd.verdict == "FAIL" ? 15 : hd.verdict == "PASS" ? 4 : 8);
    double y = 0.76;
    if (!hd.sim_verdict.empty()) {
      text(0.05, 0.76, u8cut("Simulation: " + hd.sim_verdict + " — " + hd.sim_text, 60), 6.0,
           hd.sim_verdict == "FAIL" ? 15 : 4);
      y = 0.69;
    }
    for (const auto& f : hd.failures) {
      if (y < 0.45) break;
      text(0.07, y, "failed: " + u8cut(f, 150), 2.8, 15);
      y -= 0.035;
    }
    y -= 0.02;
    for (const auto& [k, val] : std::vector<std::pair<std::string, std::string>>{
             {"scenario", hd.scenario}, {"walkrun", hd.version}, {"date", hd.date}, {"read", hd.sources}}) {
      text(0.05, y, k, 3.2);
      // Wrapped at spaces to ≈ 95 characters a line (the page is ≈ 100 wide at this size), at most three lines.
      std::string rest = val;
      for (int line = 0; line < 3 && !rest.empty(); ++line) {
        std::size_t cut = rest.size();
        if (u8len(rest) > 95) {
          cut = rest.rfind(' ', 95);
          if (cut == std::string::npos || cut == 0) cut = 95;
        }
        text(0.18, y, line == 2 ? u8cut(rest, 95) : rest.substr(0, cut), 3.2);
        rest = cut < rest.size() ? rest.substr(cut + 1) : std::string();
        if (!rest.empty()) y -= 0.03;
      }
      y -= 0.045;
    }
    y_ = y - 0.03;
  }
  void figure(const Figure& f) {
    new_page();
    text(0.04, 0.955, f.title, 4.2);
    // The caption, wrapped at ≈ 150 characters.
    std::string cap = f.caption, line1 = cap;
    if (u8len(cap) > 150) {
      std::size_t cut = cap.rfind(' ', 150);
      if (cut == std::string::npos) cut = 150;
      line1 = cap.substr(0, cut);
      text(0.04, 0.018, u8cut(cap.substr(cut + 1), 160), 2.6, 8);
    }
    text(0.04, 0.045, line1, 2.6, 8);
    // The figure's aspect, centred in the page below the title.
    const double avail_w = 0.94, avail_h = 0.86;
    double w = avail_w, h = w * f.aspect * kPageW / kPageH;
    if (h > avail_h) h = avail_h, w = h / (f.aspect * kPageW / kPageH);
    const double x0 = 0.5 - w / 2, y0 = 0.07 + (avail_h - h) / 2;
    p_.schr(0, 0.85);
    p_.schr(3.0, 1.0);
    f.draw(p_, Frame{x0, x0 + w, y0, y0 + h});
    p_.vpor(0, 1, 0, 1);
    p_.wind(0, 1, 0, 1);
    y_ = 0.0;  // a figure fills its page
  }
  void table(const Table& t) {
    const double mm = 2.5, row = 0.021;
    const std::size_t ncol = t.header.size();
    std::vector<std::size_t> width(ncol, 1);
    for (std::size_t c = 0; c < ncol; ++c) {
      width[c] = std::min<std::size_t>(u8len(t.header[c]) + 1, 41);  // + 1: headers run wider than digits
      for (const auto& r : t.rows)
        if (c < r.size()) width[c] = std::max(width[c], std::min<std::size_t>(u8len(r[c]), 90));
    }
    std::size_t total = 0;
    for (auto w : width) total += w + 2;
    // ≈ 2.5 mm text on 297 mm: 0.0064 of the width a character, measured on the rendered page (a 38-character
    // label at 0.0058 ran into the next column; sim.json's run table, "pushes (orange bands on the time axes)").
    const double char_w = std::min(0.0064, 0.92 / static_cast<double>(total));
    std::vector<double> xs(ncol);
    double x = 0.04;
    for (std::size_t c = 0; c < ncol; ++c) xs[c] = x, x += char_w * static_cast<double>(width[c] + 2);
    const std::size_t max_chars = static_cast<std::size_t>(0.92 / char_w);
    auto cell = [&](std::size_t c, const std::string& s) {
      const std::size_t room = c + 1 < ncol ? width[c] + 1 : std::max<std::size_t>(width[c], 8);
      return u8cut(s, std::min(room, max_chars));
    };
    const double fmm = std::min(mm, mm * char_w / 0.0064);
    auto head = [&](bool cont) {
      text(0.04, y_, t.title + (cont ? " (continued)" : ""), 3.6);
      y_ -= 0.03;
      if (!cont && !t.caption.empty()) {
        // Wrapped at spaces to ≈ 145 characters a line (≈ 0.006 of the page's width each at 2.4 mm, measured: at
        // 165 the tracking-errors caption ran past the right edge), at most four lines: a caption that cites its
        // source keeps the citation.
        constexpr std::size_t kLine = 145;
        std::string rest = t.caption;
        for (int line = 0; line < 4 && !rest.empty(); ++line) {
          std::size_t cut = rest.size();
          if (u8len(rest) > kLine) {
            const std::size_t bytes = u8offset(rest, kLine);
            cut = rest.rfind(' ', bytes);
            if (cut == std::string::npos || cut == 0) cut = bytes;
          }
          text(0.04, y_, line == 3 ? u8cut(rest, kLine) : rest.substr(0, cut), 2.4, 8);
          rest = cut < rest.size() ? rest.substr(cut + 1) : std::string();
          y_ -= 0.024;
        }
        y_ -= 0.002;
      }
      for (std::size_t c = 0; c < ncol; ++c) text(xs[c], y_, cell(c, t.header[c]), fmm, 1);
      p_.col0(8);
      p_.width(0.5);
      p_.join(0.04, y_ - 0.007, std::min(x, 0.97), y_ - 0.007);
      y_ -= row;
    };
    if (y_ < 0.2) new_page();
    head(false);
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (y_ < 0.04) {
        new_page();
        head(true);
      }
      const int colour = t.status[i] < 0 ? 15 : 1;
      for (std::size_t c = 0; c < ncol && c < t.rows[i].size(); ++c) text(xs[c], y_, cell(c, t.rows[i][c]), fmm, colour);
      y_ -= row;
    }
    y_ -= 0.025;
  }
  void note(const Note& n) {
    if (y_ < 0.1) new_page();
    text(0.04, y_, u8cut(n.text, 110), 3.6, n.status < 0 ? 15 : n.status > 0 ? 4 : 1);
    y_ -= 0.045;
  }
  void section(const std::string& name) {
    if (y_ < 0.25) new_page();
    text(0.04, y_, name, 5.0);
    y_ -= 0.05;
  }

 private:
  plstream p_;
  int pages_ = 0;
  double y_ = 0.0;
};

}  // namespace

std::string report_version() { return std::string(walkrun::version()) + " (" + walkrun::git_revision() + ")"; }

ReportResult write_report(const fs::path& dir, const ReportOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ReportData data = report::load_report_data(dir, options.scenario);
  const fs::path shown = options.shown_dir.value_or(dir);
  if (options.shown_dir && data.name == fs::absolute(dir).lexically_normal().filename().string())
    data.name = fs::absolute(shown).lexically_normal().filename().string();
  const std::vector<Figure> figs = report::make_figures(data, options);
  std::vector<Table> tables = report::make_tables(data);
  const std::vector<Note> notes = report::make_notes(data);
  std::vector<Snapshot> snaps = report::load_snapshots(data, kSnapshotWidth, kSnapshotBytes);

  ReportResult res;
  for (const Figure& f : figs) res.figures.push_back(f.id);
  Header hd;
  hd.title = "walkrun report: " + data.name;
  hd.scenario = data.scenario_path ? fs::absolute(*data.scenario_path).lexically_normal().string()
                                   : data.name + " (scenario file not recorded: no parameters or global-system heatmaps)";
  hd.version = report_version();
  hd.date = now_utc();
  for (const auto& s : data.sources) hd.sources += (hd.sources.empty() ? "" : ", ") + s;
  hd.sources += " in " + fs::absolute(shown).lexically_normal().string();
  if (data.verify_json) {
    res.has_verification = true;
    res.passed = data.verify_json->value("passed", false);
    hd.verdict = res.passed ? "PASS" : "FAIL";
    for (const auto& f : data.verify_json->value("failures", nlohmann::json::array()))
      hd.failures.push_back(f.is_string() ? f.get<std::string>() : f.dump());
  }
  if (data.sim) {
    res.has_simulation = true;
    res.fell = data.sim->fell;
    res.passed = res.passed && !res.fell;
    hd.sim_verdict = res.fell ? "FAIL" : "PASS";
    hd.sim_text = report::fall_text(*data.sim);
    if (res.fell) hd.failures.push_back("simulation: " + hd.sim_text);
  }

  const std::string tag = fmt::format(".report-{}", static_cast<long>(::getpid()));
  std::vector<std::pair<fs::path, std::function<void(std::ostream&)>>> files;
  std::string html;
  std::vector<std::string> svgs;
  if (options.html) {
    for (std::size_t i = 0; i < figs.size(); ++i)
      svgs.push_back(inline_svg(report::render_svg(figs[i], 900.0, (dir / (tag + ".svg")).string()), "f" + std::to_string(i) + "-"));
    // The snapshots get what the figures leave of the HTML's budget, in the order sim.json lists them.
    std::size_t used = 0;
    for (const auto& svg : svgs) used += svg.size();
    used += 200000;  // the tables, header and style, generously
    for (Snapshot& s : snaps) {
      const std::size_t b64 = (s.png.size() + 2) / 3 * 4 + 400;
      if (s.png.empty()) continue;
      if (used + b64 > kHtmlBudget) {
        s.status = fmt::format("skipped: it would take report.html past {:.1f} MB", kHtmlBudget / 1048576.0);
        s.png.clear();
      } else {
        used += b64;
        ++res.snapshots_embedded;
      }
    }
  }
  if (data.sim && !data.sim->snapshots.empty()) tables.push_back(report::snapshot_table(snaps, options.html));
  for (const Table& t : tables) res.tables.push_back(t.id);
  const std::vector<Block> blocks = layout(figs, tables, notes, snaps);
  if (options.html) {
    html = html_document(hd, blocks, svgs, figs);
    res.html = dir / "report.html";
    res.html_bytes = html.size();
    files.push_back({res.html, [&html](std::ostream& o) { o << html; }});
  }
  const fs::path pdf_scratch = dir / (tag + ".pdf");
  if (options.pdf) {
    {
      PdfWriter pdf(pdf_scratch.string());
      pdf.header(hd);
      std::string last;
      for (const Block& b : blocks) {
        if (b.snapshot) continue;  // named in the snapshot table
        if (b.note) {
          if (section_of(b) != last) pdf.section(section_of(b));
          pdf.note(*b.note);
        } else if (b.table) {
          if (section_of(b) != last) pdf.section(section_of(b));
          pdf.table(*b.table);
        } else {
          pdf.figure(*b.figure);
        }
        last = section_of(b);
      }
      res.pdf_pages = pdf.pages();
    }
    res.pdf = dir / "report.pdf";
    files.push_back({res.pdf, [&pdf_scratch](std::ostream& o) {
                       std::ifstream in(pdf_scratch, std::ios::binary);
                       if (!in) throw std::runtime_error(pdf_scratch.string() + ": PLplot wrote no PDF");
                       o << in.rdbuf();
                     }});
  }
  try {
    write_files_atomically(files);
  } catch (...) {
    std::error_code ec;
    fs::remove(pdf_scratch, ec);
    throw;
  }
  std::error_code ec;
  fs::remove(pdf_scratch, ec);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace walkrun
