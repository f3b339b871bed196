// Writing the criterion-versus-success report: CSV tables, the plots (matplotlib,
// through sim/report/report_plots.py), summary.md and index.html.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/report/report.hpp"

#ifndef GRIPSIM_REPORT_PLOTS
#define GRIPSIM_REPORT_PLOTS "sim/report/report_plots.py"
#endif

namespace gripsim::report {
namespace {

namespace fs = std::filesystem;

// The figures report_plots.py draws, with their captions, in page order. A wide figure (a bar
// per predictor, or three panels) takes the page's width: at half of it its labels are unreadable.
struct Figure {
  const char* file;
  const char* caption;
  bool wide = false;
  bool two_engines = false;  // drawn for a store whose trials two engines ran (from engines_pairs)
};
const Figure kFigures[] = {
    {"auc.png",
     "ROC-AUC of every predictor for the clean label within shapes (pairs of trials of one shape) and pooled over "
     "shapes, with 95% bootstrap intervals over shapes (0.5: chance; up is better).",
     true},
    {"forest.png",
     "Per shape: the within-shape AUC of the merged quality and of epsilon with 95% bootstrap intervals over the "
     "shape's configurations; shapes with one outcome only are listed without a point.",
     true},
    {"resistance.png",
     "Spearman of every predictor with the in-plane force and torque the grip resisted, with 95% bootstrap "
     "intervals over shapes, oriented so that up means better grips resist more (resistance.csv holds the raw "
     "values: for the criteria and qualities, negative is predictive).",
     true},
    {"wrench.png",
     "Within shapes: Spearman of every predictor with the grip's wrench space at the end of the hold (the weakest "
     "in-plane force, the weaker torque and the force over mu times the grip force), averaged over shapes, with 95% "
     "bootstrap intervals over shapes; oriented so that up means better grips are stronger (wrench.csv).",
     true},
    {"roc.png", "ROC curves (pooled over shapes) of the merged quality and the baselines; the legend gives each "
                "one's within-shape and pooled AUC."},
    {"pr.png", "Precision-recall curves of the same predictors, pooled and within shapes (each trial scored by its "
               "predictor's percentile among its shape's trials); the legend gives the average precision."},
    {"spearman.png", "Per-configuration clean rate against the configuration's quality rank within its shape (1: the "
                     "shape's best tried grip by the sum) and against the learned probability on held-out shapes, "
                     "coloured by shape; marker area: trials.", true},
    {"selection.png", "Selection: mean over shapes of the clean rate of a random tried grip, the top-1 and top-k by "
                      "each predictor, and the most successful tried grip (oracle), with 95% bootstrap intervals over "
                      "shapes."},
    {"reliability.png", "Reliability diagram of the learned probability on held-out shapes (equal-count bins), with "
                        "the number of trials per bin."},
    {"conditions.png", "Clean rate against friction, weight and positioning error per quartile of the quality rank "
                       "within each shape, with 95% bootstrap intervals over shapes.", true},
    {"learned_weights.png", "Learned weights of the ten criteria per standard deviation of the transformed criterion "
                            "(positive: lower values, more clean grips)."},
    {"measures.png", "Spearman correlation of each criterion with the thesis's experimental measures."},
    {"engines_auc.png",
     "Two engines: ROC-AUC of every predictor for each engine's clean label of the same trials, with 95% bootstrap "
     "intervals over shapes.",
     true, true},
    {"engines_bland_altman.png",
     "Two engines: Bland-Altman plots of the tilt and the in-hand shift over the pairs both engines held (difference "
     "against mean; bias and 95% limits of agreement dashed).",
     true, true},
    {"engines_wrench.png",
     "Two engines: Bland-Altman plot of the wrench space's weakest in-plane force (wrench_force_n) of the same "
     "trials over the pairs both engines held, with the median ratio, bias and 95% limits of agreement; beside it "
     "the two engines' figures against each other, with the line of equality and +-20%.",
     true, true},
};

// The plotting script reads the section's tables of two engines: of more, each pair's names differ.
bool drawn(const Figure& f, const Report& rep) { return !f.two_engines || rep.table("engines_pairs"); }

// CSV: six significant digits, empty where undefined. Pages: three decimals, "-" where undefined.
std::string reportCsvCell(const ReportCell& c) {
  if (!std::isfinite(c.number)) return "";
  if (c.integer) return std::to_string(static_cast<long long>(c.number));
  return formatSignificant(c.number + 0.0, 6);  // + 0.0: no "-0"
}
std::string pageText(const ReportCell& c) {
  if (!c.numeric) return c.text;
  if (!std::isfinite(c.number)) return "-";
  if (c.integer) return reportCsvCell(c);
  return formatFixed(std::abs(c.number) < 5e-4 ? 0.0 : c.number, 3);  // no "-0.000"
}
std::string html(const std::string& t) {
  std::string o;
  for (char ch : t) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

// A column name that may break after each underscore: long names otherwise push wide tables
// past the page's width.
std::string breakableHeader(const std::string& name) {
  std::string o;
  for (char ch : html(name)) {
    o += ch;
    if (ch == '_') o += "<wbr>";
  }
  return o;
}

void writeFile(const fs::path& p, const std::string& text) { io::writeFileAtomic(p.string(), text); }

std::string toCsv(const ReportTable& t) {
  std::ostringstream o;
  io::writeCsvRow(o, t.columns);
  std::vector<std::string> cells;
  for (const auto& row : t.rows) {
    cells.clear();
    for (const auto& c : row) cells.push_back(c.numeric ? reportCsvCell(c) : c.text);
    io::writeCsvRow(o, cells);
  }
  return o.str();
}

std::string toMarkdown(const ReportTable& t) {
  std::ostringstream o;
  o << "|";
  for (const auto& c : t.columns) o << " " << c << " |";
  o << "\n|";
  for (std::size_t i = 0; i < t.columns.size(); ++i) o << " --- |";
  o << "\n";
  for (const auto& row : t.rows) {
    o << "|";
    for (const auto& c : row) o << " " << pageText(c) << " |";
    o << "\n";
  }
  return o.str();
}

std::string toHtml(const ReportTable& t) {
  std::ostringstream o;
  o << "<h2 id=\"" << t.name << "\">" << html(t.title) << "</h2>\n<p>" << html(t.note) << " <a href=\"" << t.name
    << ".csv\">" << t.name << ".csv</a> (" << t.rows.size() << " rows)</p>\n";
  if (t.page_rows <= 0 || t.rows.empty()) return o.str();  // an empty table's note says why
  o << "<table>\n<tr>";
  for (const auto& c : t.columns) o << "<th>" << breakableHeader(c) << "</th>";
  o << "</tr>\n";
  for (std::size_t r = 0; r < t.rows.size() && r < static_cast<std::size_t>(t.page_rows); ++r) {
    o << "<tr>";
    for (const auto& c : t.rows[r]) o << (c.numeric ? "<td class=\"n\">" : "<td>") << html(pageText(c)) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  if (t.rows.size() > static_cast<std::size_t>(t.page_rows))
    o << "<p>(first " << t.page_rows << " rows; all in the CSV)</p>\n";
  return o.str();
}

// Runs `python script out_dir` with stdout and stderr in out_dir/plots.log; "" on success.
std::string runPlotScript(const std::string& python, const std::string& script, const fs::path& out_dir) {
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) return "the plotting script " + script + " is missing";
  if (::access(python.c_str(), X_OK) != 0) return "the Python interpreter " + python + " is missing";
  const std::string log = (out_dir / "plots.log").string();
  const pid_t pid = ::fork();
  if (pid < 0) return "cannot start " + python;
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::setenv("MPLBACKEND", "Agg", 1);
    const std::string dir = out_dir.string();
    char* argv[] = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()), const_cast<char*>(dir.c_str()),
                    nullptr};
    ::execv(python.c_str(), argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    fs::remove(log, ec);
    return "";
  }
  // The log's last line usually names the problem (an ImportError, ...).
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return python + " " + script + " failed" + (last.empty() ? "" : ": " + last) + " (see plots.log)";
}

// "v [lo, hi]"; "undefined" for no value, the value alone without an interval.
std::string interval(double v, double lo, double hi) {
  if (!std::isfinite(v)) return "undefined";
  if (!std::isfinite(lo) || !std::isfinite(hi)) return pageText(v);
  return pageText(v) + " [" + pageText(lo) + ", " + pageText(hi) + "]";
}

// The quality under the held-or-clean label and against the in-plane resistance, for both pages.
std::string oracleHeadline(const Report& rep) {
  const PredictorStats* q = rep.predictor("quality");
  std::string s = "Under the held-or-clean label (" + std::to_string(rep.held_or_clean) + " of " +
                  std::to_string(rep.used) + " used trials clean or held) the merged quality has pooled AUC " +
                  interval(q->auc_held, q->auc_held_lo, q->auc_held_hi) + ". ";
  if (rep.resisted == 0)
    return s + "In-plane resistance: no trial has a resisted force or torque (" +
           (rep.held_or_clean == 0 ? "no trial was clean or held" : "the disturbance phase was off") + ").";
  return s + "In-plane resistance over " + std::to_string(rep.resisted) +
         " clean or held trials: Spearman of the quality with the resisted force " +
         interval(q->spearman_force, q->force_lo, q->force_hi) + " and torque " +
         interval(q->spearman_torque, q->torque_lo, q->torque_hi) +
         " (lower quality values are better, so a negative Spearman means that better grips resist more).";
}

// The learned weights on held-out shapes, for both pages (their verdict is the selection test's).
std::string learnedHeadline(const Report& rep) {
  if (!rep.learned_fitted) return "Learned weights: not fitted (" + rep.learned_note + ").";
  const PredictorStats* l = rep.predictor("learned");
  return "Learned weights (nested leave-one-shape-out, every shape predicted by a model that never saw it): AUC "
         "within shapes " + interval(l->auc_within, l->auc_within_lo, l->auc_within_hi) + ", pooled " +
         interval(l->auc, l->auc_lo, l->auc_hi) +
         "; as a selector see the verdict above and the learned_selection table. The model is in weights.json "
         "(gripsim rank --weights weights.json ranks by it).";
}

// The headline figures, within shapes first, for both pages.
std::string qualityHeadline(const Report& rep) {
  const PredictorStats* q = rep.predictor("quality");
  const PredictorStats* eps = rep.predictor("epsilon");
  const auto auc = [](const PredictorStats* p, bool within) {
    const double v = within ? p->auc_within : p->auc;
    if (!std::isfinite(v)) return std::string("undefined (") + p->why_undefined + ")";
    return within ? interval(v, p->auc_within_lo, p->auc_within_hi) : interval(v, p->auc_lo, p->auc_hi);
  };
  return "Merged quality, clean label: AUC within shapes " + auc(q, true) + ", Spearman within shapes " +
         interval(q->spearman_within, q->spearman_within_lo, q->spearman_within_hi) + "; pooled over shapes AUC " +
         auc(q, false) + ", Spearman " + interval(q->spearman, q->spearman_lo, q->spearman_hi) +
         ". Epsilon: AUC within shapes " + auc(eps, true) + ", pooled " + auc(eps, false) + ".";
}

// Which trials the tables are over, for a store of both engines; "" for one engine.
std::string engineScope(const Report& rep) {
  if (rep.engine_trials.size() < 2) return "";
  long total = 0;
  for (const auto& [engine, n] : rep.engine_trials) total += n;
  return "Every table but the Two engines section is over the " + rep.engine + " trials only (" +
         std::to_string(rep.trials) + " of the " + std::to_string(total) +
         " stored): the engines are never pooled (gripsim report --engine ENGINE reports another engine's).";
}

// The Two engines section's headline of one pair of engines, for both pages.
std::string enginesHeadline(const EngineComparison& c) {
  return "Two engines, " + c.engines[0] + " and " + c.engines[1] + ": over the " + std::to_string(c.pairs) +
         " trials both ran and both graded, the clean label agrees in " + pageText(c.clean_agreement) +
         " of them, Cohen's kappa " + interval(c.clean_kappa, c.clean_kappa_lo, c.clean_kappa_hi) +
         "; held-or-clean agrees in " + pageText(c.held_agreement) + ", kappa " +
         interval(c.held_kappa, c.held_kappa_lo, c.held_kappa_hi) + ". The merged quality's AUC is " +
         pageText(c.quality_auc[0]) + " under " + c.engines[0] + " and " + pageText(c.quality_auc[1]) + " under " +
         c.engines[1] + " (difference " + interval(c.quality_delta, c.quality_delta_lo, c.quality_delta_hi) + ").";
}

// The one-line note the rendering script wrote beside a picture (DIR/<name>.txt: the object's
// height above the table at that moment), "" when there is none.
std::string pictureNote(const fs::path& dir, const std::string& png) {
  std::ifstream in(dir / fs::path(png).replace_extension(".txt"));
  std::string line;
  std::getline(in, line);
  return line;
}

// The rendered end states of the disagreements a table lists that tools/engine_snapshots.py wrote.
std::string snapshotGallery(const Report& rep, const ReportTable& table, const fs::path& dir) {
  std::ostringstream o;
  const std::string pair = table.name.substr(std::string("engines_disagreements").size());  // "" or "_<a>_<b>"
  o << "<h3 id=\"engine_snapshots" << html(pair) << "\">End states of the listed trials</h3>\n";
  int shown = 0;
  for (const auto& s : rep.engine_snapshots) {
    if (s.table != table.name) continue;
    const auto& names = s.engines;
    std::error_code ec;
    if (!fs::is_regular_file(dir / s.files[0], ec) && !fs::is_regular_file(dir / s.files[1], ec)) continue;
    ++shown;
    o << "<figure class=\"pair\">";
    for (std::size_t k = 0; k < 2; ++k)
      if (fs::is_regular_file(dir / s.files[k], ec))
        o << "<img src=\"" << html(s.files[k]) << "\" alt=\"" << html(names[k]) << " end state\">";
    o << "<figcaption>" << html(s.caption) << " (left " << html(names[0]);
    if (const std::string note = pictureNote(dir, s.files[0]); !note.empty()) o << ": " << html(note);
    o << "; right " << html(names[1]);
    if (const std::string note = pictureNote(dir, s.files[1]); !note.empty()) o << ": " << html(note);
    o << ")</figcaption></figure>\n";
  }
  if (shown == 0)
    o << "<p>Not rendered yet: <code>tools/engine_snapshots.py " << html(fs::path(rep.db_path).filename().string())
      << " DIR</code> renders each engine's end state of the listed trials (gripsim snapshot) into this folder and "
         "rewrites this page.</p>\n";
  return o.str();
}

// The gallery's drawings and snapshots that tools/gallery.py wrote, one row of grips per shape.
std::string gripGallery(const Report& rep, const fs::path& dir) {
  std::ostringstream o;
  std::error_code ec;
  int shown = 0;
  std::string shape;
  for (const auto& g : rep.gallery) {
    if (!fs::is_regular_file(dir / g.files[0], ec) && !fs::is_regular_file(dir / g.files[1], ec)) continue;
    if (g.shape != shape) o << (shape.empty() ? "" : "</div>\n") << "<div class=\"shape\">";
    shape = g.shape;
    ++shown;
    o << "<figure class=\"grip\">";
    for (const auto& f : g.files)
      if (fs::is_regular_file(dir / f, ec)) o << "<img src=\"" << html(f) << "\" alt=\"" << html(g.caption) << "\">";
    const std::string note = pictureNote(dir, g.files[1]);
    o << "<figcaption>" << html(g.caption) << (note.empty() ? "" : "; " + html(note)) << "</figcaption></figure>";
  }
  if (shown > 0) return o.str() + "</div>\n";
  return "<p>Pictures not drawn yet: <code>tools/gallery.py " + html(fs::path(rep.db_path).filename().string()) +
         " DIR</code> draws each listed grip (gripsim draw --config) and renders the end of its listed trial "
         "(gripsim snapshot --camera side) into this folder, and rewrites this page.</p>\n";
}

// The plots through the plotting script: stale ones first removed, so that a failed run cannot show
// old figures; what was written, or why not.
PlotOutcome writePlots(const Report& rep, const fs::path& dir, const ReportOptions& opt) {
  std::error_code ec;
  const auto expected_figures = static_cast<std::size_t>(
      std::count_if(std::begin(kFigures), std::end(kFigures), [&](const Figure& f) { return drawn(f, rep); }));
  PlotOutcome plots;
  for (const auto& f : kFigures) fs::remove(dir / f.file, ec);
  if (!opt.plots) {
    plots.problem = "plots not requested (--no-plots)";
  } else {
    const char* env_python = std::getenv("GRIPSIM_PYTHON");
    // Not `python3` from PATH: here that may be a pyenv without matplotlib (Debian's is in /usr/bin).
    const std::string python = !opt.python.empty() ? opt.python : env_python && *env_python ? env_python : "/usr/bin/python3";
    const std::string script = opt.plot_script.empty() ? GRIPSIM_REPORT_PLOTS : opt.plot_script;
    plots.problem = runPlotScript(python, script, dir);
    plots.ok = plots.problem.empty();
  }
  for (const auto& f : kFigures)
    if (drawn(f, rep) && fs::is_regular_file(dir / f.file, ec)) plots.written.push_back(f.file);
  if (plots.ok && plots.written.size() != expected_figures) {
    plots.ok = false;
    plots.problem = "the plotting script wrote " + std::to_string(plots.written.size()) + " of " +
                    std::to_string(expected_figures) + " figures";
  }
  return plots;
}

// summary.md: the verdict, the headlines and the main tables.
std::string summaryMarkdown(const Report& rep, const PlotOutcome& plots) {
  std::ostringstream md;
  md << "# Criterion-versus-success report: campaign '" << rep.campaign << "'\n\n"
     << "Database `" << fs::path(rep.db_path).filename().string() << "`: " << rep.trials << " trials over "
     << rep.shapes << " shapes and " << rep.configs << " configurations; " << rep.used << " used ("
     << rep.successes << " successes, " << pageText(static_cast<double>(rep.successes) / static_cast<double>(rep.used))
     << "), " << rep.unstable << " unstable and " << rep.errors << " failed to run, left out.\n\n";
  if (const std::string scope = engineScope(rep); !scope.empty()) md << scope << "\n\n";
  md << "## Verdict\n\n";
  for (const auto& sentence : rep.verdict) md << "- " << sentence << "\n";
  md << "\n" << qualityHeadline(rep) << "\n\n" << oracleHeadline(rep) << "\n\n" << learnedHeadline(rep) << "\n\n";
  for (const auto& c : rep.engine_pairs) md << enginesHeadline(c) << "\n\n";
  for (const auto& w : rep.warnings) md << "**Warning:** " << w << ".\n\n";
  md << "Sign convention: " << rep.tables.front().note << "\n\n";
  std::vector<std::string> md_tables{"criteria",          "criteria_legend",  "shapes",       "outcomes",
                                     "labels",            "resistance",       "wrench",           "baselines",    "selection_summary",
                                     "selection_shapes",  "learned_selection", "calibration", "learned_weights",
                                     "learned_folds"};
  for (const auto& t : rep.tables)  // the pairs: CSV only
    if (inEngineSection(t.name) && t.name.compare(0, std::string("engines_pairs").size(), "engines_pairs") != 0)
      md_tables.push_back(t.name);
  for (const auto& name : md_tables) {
    const ReportTable* t = rep.table(name);
    md << "## " << t->title << "\n\n";
    // Every table's note but the criteria's, which is the sign convention above.
    if (t->note != rep.tables.front().note) md << t->note << "\n\n";
    if (!t->rows.empty()) md << toMarkdown(*t) << "\n";
  }
  md << "Every table is in a CSV file beside this summary";
  if (plots.ok) md << "; the plots are PNG files beside it and in index.html.\n";
  else md << ". Plots are missing: " << plots.problem << ".\n";
  return md.str();
}

// index.html: the verdict, the headlines, the figures and every table.
std::string indexHtml(const Report& rep, const PlotOutcome& plots, const fs::path& dir) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gripsim report: "
    << html(rep.campaign) << "</title>\n<style>body{font-family:sans-serif;max-width:82em;margin:auto;padding:1em}"
    << "table{border-collapse:collapse;margin:0.5em 0;font-size:0.85em}td,th{border:1px solid #bbb;padding:2px 5px}"
    << "td.n{text-align:right;font-variant-numeric:tabular-nums}figure{display:inline-block;margin:0.5em;"
    << "max-width:45%}figure.wide{display:block;max-width:100%}figure img{max-width:100%}.warn{color:#a00}"
    << "figure.pair{display:block;max-width:100%}figure.pair img{max-width:49%;margin-right:1%}"
    << "ul.verdict li{margin:0.3em 0}div.shape{display:flex;gap:1%;margin:0.5em 0}"
    << "figure.grip{margin:0;flex:1}figure.grip img{max-width:49%;margin-right:1%}"
    << "</style></head><body>\n"
    << "<h1>Do the thesis's criteria predict which grips hold? Campaign " << html(rep.campaign) << "</h1>\n<p>"
    << html(fs::path(rep.db_path).filename().string()) << ": " << rep.trials << " trials, " << rep.shapes
    << " shapes, " << rep.configs << " configurations; " << rep.used << " used (" << rep.successes
    << " successes), " << rep.unstable << " unstable and " << rep.errors << " failed to run, left out.</p>\n";
  if (const std::string scope = engineScope(rep); !scope.empty()) h << "<p>" << html(scope) << "</p>\n";
  h << "<h2 id=\"verdict\">Verdict</h2>\n<ul class=\"verdict\">\n";
  for (const auto& sentence : rep.verdict) h << "<li>" << html(sentence) << "</li>\n";
  h << "</ul>\n<p>" << html(qualityHeadline(rep)) << "</p>\n<p>" << html(oracleHeadline(rep)) << "</p>\n<p>"
    << html(learnedHeadline(rep)) << "</p>\n";
  for (const auto& c : rep.engine_pairs) h << "<p>" << html(enginesHeadline(c)) << "</p>\n";
  for (const auto& w : rep.warnings) h << "<p class=\"warn\">Warning: " << html(w) << ".</p>\n";
  h << "<p>" << html(rep.tables.front().note) << "</p>\n<h2>Figures</h2>\n";
  if (!plots.ok) h << "<p class=\"warn\">Plots are missing: " << html(plots.problem) << ".</p>\n";
  for (const auto& f : kFigures)
    if (std::find(plots.written.begin(), plots.written.end(), f.file) != plots.written.end())
      h << (f.wide ? "<figure class=\"wide\">" : "<figure>") << "<img src=\"" << f.file << "\" alt=\""
        << html(f.caption) << "\"><figcaption>" << html(f.caption) << "</figcaption></figure>\n";
  for (const auto& t : rep.tables) {
    h << toHtml(t);
    if (t.name.compare(0, std::string("engines_disagreements").size(), "engines_disagreements") == 0)
      h << snapshotGallery(rep, t, dir);
    if (t.name == "gallery") h << gripGallery(rep, dir);
  }
  h << "<p>Written by <code>gripsim report</code>; summary in <a href=\"summary.md\">summary.md</a>.</p>\n</body></html>\n";
  return h.str();
}

}  // namespace

PlotOutcome writeReport(const Report& rep, const std::string& out_dir, const ReportOptions& opt) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError(out_dir, "cannot create the output folder");
  for (const auto& t : rep.tables) writeFile(dir / (t.name + ".csv"), toCsv(t));
  // A Two engines table of an earlier report in this folder would be plotted and read as this one's.
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".csv" && inEngineSection(entry.path().stem().string()) &&
        !rep.table(entry.path().stem().string()))
      stale.push_back(entry.path());
  for (const auto& f : stale) fs::remove(f, ec);
  // No fit, no file: a stale weights.json would read as this campaign's.
  if (rep.learned_fitted) writeFile(dir / "weights.json", io::weightsJson(rep.learned));
  else fs::remove(dir / "weights.json", ec);

  const PlotOutcome plots = writePlots(rep, dir, opt);
  writeFile(dir / "summary.md", summaryMarkdown(rep, plots));
  writeFile(dir / "index.html", indexHtml(rep, plots, dir));
  return plots;
}

}  // namespace gripsim::report
