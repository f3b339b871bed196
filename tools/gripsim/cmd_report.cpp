// gripsim report DB --out DIR (docs/design.md §Report): the criterion-versus-success report of a
// campaign.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "gripsim/error.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/report/report.hpp"

namespace gripsim::cli {

void addReportCommand(CLI::App& app) {
  struct Opts {
    std::string db, out;
    report::ReportOptions report;
    bool no_plots = false;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("report", "The criterion-versus-success report of a campaign database");
  cmd->add_option("DB", o->db, "campaign database (from gripsim campaign)")->required();
  cmd->add_option("--out", o->out, "output folder: index.html, summary.md, one CSV per table, PNG plots")->required();
  cmd->add_option("--bootstrap", o->report.bootstrap, "bootstrap replicates over shapes")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--seed", o->report.seed, "seed of the bootstrap")->capture_default_str();
  cmd->add_option("--top-k", o->report.top_k, "k of the top-k selection and precision at k")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option_function<std::string>(
      "--engine",
      [o](const std::string& name) {
        o->report.engine = physics::parseEngine(name);
        if (!o->report.engine)
          throw InputError("--engine", "unknown engine '" + name + "' (expected " + physics::engineChoices() + ")");
      },
      "the engine whose trials the tables use (default: " + std::string(physics::engineRegistry().front().name) +
          " when the database holds it, else the first engine it holds); a database of several engines also gets the "
          "Two engines section, over each pair of them");
  cmd->add_option("--disagreements", o->report.disagreements, "trials listed in engines_disagreements")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--python", o->report.python, "Python with matplotlib (default $GRIPSIM_PYTHON or /usr/bin/python3)");
  cmd->add_flag("--nonneg-weights", o->report.nonneg_weights,
                "constrain the learned weights to >= 0 (every criterion is lower-is-better)");
  cmd->add_flag("--no-plots", o->no_plots, "write the tables and pages only");
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing on success");
  cmd->callback([o] {
    o->report.plots = !o->no_plots;
    const report::Report rep = report::computeReport(report::loadReportData(o->db), o->report);
    const report::PlotOutcome plots = report::writeReport(rep, o->out, o->report);
    if (!plots.ok && o->report.plots) std::cerr << "gripsim: warning: " << o->out << ": plots missing: " << plots.problem << "\n";
    for (const auto& w : rep.warnings) std::cerr << "gripsim: warning: " << o->db << ": " << w << "\n";
    if (o->quiet) return;
    const auto* q = rep.predictor("quality");
    const auto* e = rep.predictor("epsilon");
    std::printf("report of campaign '%s': %ld %strials, %ld used (%ld successes), %ld unstable, %ld errors\n",
                rep.campaign.c_str(), rep.trials, rep.engine_trials.size() > 1 ? (rep.engine + " ").c_str() : "",
                rep.used, rep.successes, rep.unstable, rep.errors);
    // An undefined figure is said in words, never printed as nan.
    const auto figure = [](double v, double lo, double hi) {
      char buf[96];
      if (!std::isfinite(v)) return std::string("undefined");
      if (std::isfinite(lo) && std::isfinite(hi)) std::snprintf(buf, sizeof buf, "%.3f [%.3f, %.3f]", v, lo, hi);
      else std::snprintf(buf, sizeof buf, "%.3f", v);
      return std::string(buf);
    };
    std::printf("quality AUC within shapes %s, pooled %s; epsilon within shapes %s, pooled %s%s\n",
                figure(q->auc_within, q->auc_within_lo, q->auc_within_hi).c_str(),
                figure(q->auc, q->auc_lo, q->auc_hi).c_str(), figure(e->auc_within, NAN, NAN).c_str(),
                figure(e->auc, NAN, NAN).c_str(), q->why_undefined.empty() ? "" : (" (" + q->why_undefined + ")").c_str());
    if (rep.learned_fitted) {
      const auto* l = rep.predictor("learned");
      std::printf("learned weights AUC within shapes %s, pooled %s (nested leave-one-shape-out)\n",
                  figure(l->auc_within, l->auc_within_lo, l->auc_within_hi).c_str(),
                  figure(l->auc, l->auc_lo, l->auc_hi).c_str());
    } else {
      std::printf("learned weights: not fitted (%s)\n", rep.learned_note.c_str());
    }
    std::printf("quality AUC held-or-clean %s (pooled; %ld of %ld used trials clean or held)\n",
                figure(q->auc_held, q->auc_held_lo, q->auc_held_hi).c_str(), rep.held_or_clean, rep.used);
    if (rep.resisted == 0)
      std::printf("in-plane resistance: none stored (%s)\n",
                  rep.held_or_clean == 0 ? "no trial clean or held" : "disturbance phase off");
    else
      std::printf("quality spearman with resisted force %.3f [%.3f, %.3f], torque %.3f [%.3f, %.3f] over %ld trials "
                  "(negative: better grips resist more)\n",
                  q->spearman_force, q->force_lo, q->force_hi, q->spearman_torque, q->torque_lo, q->torque_hi,
                  q->n_resisted);
    for (const report::EngineComparison& c : rep.engine_pairs)
      std::printf("engines %s and %s: %ld paired trials; clean label agreement %.3f, kappa %.3f [%.3f, %.3f]; "
                  "held-or-clean kappa %.3f; quality AUC %.3f and %.3f, difference %.3f [%.3f, %.3f]\n",
                  c.engines[0].c_str(), c.engines[1].c_str(), c.pairs, c.clean_agreement, c.clean_kappa,
                  c.clean_kappa_lo, c.clean_kappa_hi, c.held_kappa, c.quality_auc[0], c.quality_auc[1],
                  c.quality_delta, c.quality_delta_lo, c.quality_delta_hi);
    std::printf("written to %s/index.html%s\n", o->out.c_str(), plots.ok ? "" : " (without plots)");
  });
}

}  // namespace gripsim::cli
