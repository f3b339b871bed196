// The campaign's trial list: ranked shapes, chosen configurations, trial keys and seeds.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>

#include "campaign_util.hpp"
#include "gripsim/epsilon.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/physics/trial_fields.hpp"

namespace gripsim::campaign {

std::string TrialKey::text() const {
  return shape + "|" + std::to_string(config_id) + "|" + std::to_string(condition) + "|" + std::to_string(repeat);
}
std::string TrialKey::label() const { return text() + "|" + physics::engineName(engine); }
bool TrialKey::operator<(const TrialKey& o) const {
  return std::tie(shape, config_id, condition, repeat, engine) <
         std::tie(o.shape, o.config_id, o.condition, o.repeat, o.engine);
}
bool TrialKey::operator==(const TrialKey& o) const {
  return std::tie(shape, config_id, condition, repeat, engine) ==
         std::tie(o.shape, o.config_id, o.condition, o.repeat, o.engine);
}

std::uint64_t trialSeed(std::uint64_t campaign_seed, const TrialKey& key) {
  const std::uint64_t s = splitmix64(campaign_seed ^ fnv1a64(key.text())) >> 1;
  return s == 0 ? 1 : s;
}

std::vector<int> selectConfigurations(const Ranking& r, const ConfigSelection& sel, std::uint64_t seed) {
  const auto& order = r.config_order;
  if (sel.all) return order;
  const std::size_t n = order.size();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(sel.top, 0)), n);
  std::vector<int> ids(order.begin(), order.begin() + static_cast<long>(k));
  const std::size_t rest = n - k;
  const std::size_t strata = std::min<std::size_t>(static_cast<std::size_t>(std::max(sel.sample, 0)), rest);
  for (std::size_t j = 0; j < strata; ++j) {
    const std::size_t lo = k + j * rest / strata, hi = k + (j + 1) * rest / strata;
    ids.push_back(order[lo + splitmix64(seed ^ splitmix64(j)) % (hi - lo)]);
  }
  return ids;
}

std::vector<Ranking> rankCampaignShapes(const Campaign& c, int jobs) {
  const std::size_t n = c.shapes.size();
  std::vector<Ranking> out(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<io::LoadNotes> notes(n);
  std::size_t next = 0;
  std::mutex m;
  auto work = [&] {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(m);
        if (next >= n) return;
        i = next++;
      }
      try {
        Contour contour = io::loadShape(c.shapes[i].source, c.shapes[i].scale, c.shapes[i].mesh, &notes[i]);
        out[i] = rankContour(contour, c.selection);
        if (c.weights) rankByLearnedWeights(out[i], *c.weights);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  // The first failing shape in campaign order, whatever thread met it.
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

Plan buildPlan(const Campaign& c, std::vector<Ranking> rankings, bool with_epsilon) {
  if (rankings.size() != c.shapes.size()) throw std::logic_error("buildPlan: one ranking per shape expected");
  Plan plan;
  for (std::size_t si = 0; si < c.shapes.size(); ++si) {
    const auto& shape = c.shapes[si];
    const Ranking& r = rankings[si];
    for (int id : selectConfigurations(r, shape.configs, splitmix64(c.seed ^ fnv1a64(shape.name)))) {
      const RankedConfiguration& rc = r.configs.at(static_cast<std::size_t>(id));
      PlannedTrial base;
      base.shape_index = static_cast<int>(si);
      base.rank = rc.rank;
      base.grasp_id = rc.config.grasp_id;
      base.two_finger = rc.config.two_finger;
      base.criteria = rc.criteria;
      base.quality = rc.quality;
      base.grasp_quality = r.grasps.at(static_cast<std::size_t>(rc.config.grasp_id)).quality;
      if (with_epsilon) base.epsilon = configurationEpsilon(rc.config, r.contour, c.selection.criteria.mu).l1;
      for (std::size_t ci = 0; ci < c.conditions.size(); ++ci)
        for (int rep = 0; rep < c.repeats; ++rep)
          for (const physics::EngineKind engine : c.engines) {
            PlannedTrial t = base;
            t.key = {shape.name, id, static_cast<int>(ci), rep, engine};
            t.conditions = c.conditions[ci];
            t.conditions.seed = trialSeed(c.seed, t.key);
            plan.trials.push_back(std::move(t));
          }
    }
  }
  std::sort(plan.trials.begin(), plan.trials.end(),
            [](const PlannedTrial& a, const PlannedTrial& b) { return a.key < b.key; });
  plan.rankings = std::move(rankings);
  return plan;
}

std::string planFingerprint(const Plan& plan) {
  std::uint64_t h = 0x6a09e667f3bcc908ULL;
  for (const auto& t : plan.trials) {
    std::string s = t.key.text() + " " + std::to_string(t.rank) + " " + std::to_string(t.grasp_id) + " " +
                    (t.two_finger ? "2" : "3");
    // Bullet trials hash as before engines existed: a store of then keeps its fingerprint.
    if (t.key.engine != physics::EngineKind::Bullet) s += std::string(" engine=") + physics::engineName(t.key.engine);
    for (double v : t.criteria) s += " " + formatShortest(v);
    s += " " + formatShortest(t.quality) + " " + formatShortest(t.grasp_quality) + " " +
         (t.epsilon ? formatShortest(*t.epsilon) : "-");
    for (const auto& f : physics::conditionFields()) s += " " + formatShortest(std::get<double>(f.get(t.conditions)));
    s += " " + std::to_string(t.conditions.seed);
    h = splitmix64(h ^ fnv1a64(s));
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%zu trials %016llx", plan.trials.size(), static_cast<unsigned long long>(h));
  return buf;
}

std::pair<int, int> parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    throw InputError("--shard", "expected K/N with 1 <= K <= N, got '" + text + "'");
  return {k, n};
}

}  // namespace gripsim::campaign
