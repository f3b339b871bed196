// weights.json: writing and strict reading of the learned weights.
#include "gripsim/io/weights_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gripsim/error.hpp"

namespace gripsim::io {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "gripsim-weights 1";
constexpr const char* kModel = "P(clean) = 1 / (1 + exp(-(intercept - sum of weight * transform(criterion))))";

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& what) {
  throw InputError(source, "key '" + key + "': " + what);
}

const json& member(const json& obj, const std::string& name, const std::string& key, const std::string& source) {
  const auto it = obj.find(name);
  if (it == obj.end()) bad(source, key, "missing");
  return *it;
}

double finite(const json& v, const std::string& key, const std::string& source) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(source, key, "must be a finite number");
  return v.get<double>();
}

void onlyKeys(const json& obj, const std::set<std::string>& allowed, const std::string& prefix,
              const std::string& source) {
  for (const auto& [k, v] : obj.items())
    if (!allowed.count(k)) bad(source, prefix + k, "unknown key");
}

}  // namespace

std::string weightsJson(const LearnedWeights& w) {
  // In the order of the header's description, not sorted.
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["format"] = kFormat;
  j["campaign"] = w.campaign;
  j["model"] = kModel;
  j["clip_level"] = w.clip_level;
  j["intercept"] = w.intercept;
  nlohmann::ordered_json crit = nlohmann::ordered_json::object();
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const CriterionWeight& c = w.criteria[static_cast<std::size_t>(k)];
    crit[criterionName(k)] = {{"transform", transformName(c.transform)}, {"clip_at", c.clip_at}, {"weight", c.weight}};
  }
  j["criteria"] = crit;
  nlohmann::ordered_json val = nlohmann::ordered_json::object();
  for (const auto& [name, x] : w.validation) val[name] = std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
  j["validation"] = val;
  return j.dump(2) + "\n";
}

LearnedWeights parseWeights(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source, "not a weights file: invalid JSON at byte " + std::to_string(e.byte));
  } catch (const json::exception&) {  // a number out of double's range (1e999)
    throw InputError(source, "not a weights file: a number out of range");
  }
  if (!j.is_object()) throw InputError(source, "not a weights file: not a JSON object");
  onlyKeys(j, {"format", "campaign", "model", "clip_level", "intercept", "criteria", "validation"}, "", source);
  const json& format = member(j, "format", "format", source);
  if (format != kFormat) bad(source, "format", std::string("must be \"") + kFormat + "\"");
  LearnedWeights w;
  const json& campaign = member(j, "campaign", "campaign", source);
  if (!campaign.is_string()) bad(source, "campaign", "must be a string");
  w.campaign = campaign.get<std::string>();
  if (const auto it = j.find("model"); it != j.end() && !it->is_string()) bad(source, "model", "must be a string");
  w.clip_level = finite(member(j, "clip_level", "clip_level", source), "clip_level", source);
  if (w.clip_level < 0 || w.clip_level > 1) bad(source, "clip_level", "must be in [0, 1]");
  w.intercept = finite(member(j, "intercept", "intercept", source), "intercept", source);
  const json& crit = member(j, "criteria", "criteria", source);
  if (!crit.is_object()) bad(source, "criteria", "must be an object with c1-c6 and s1-s4");
  std::set<std::string> names;
  for (int k = 0; k < kNumQualityCriteria; ++k) names.insert(criterionName(k));
  onlyKeys(crit, names, "criteria.", source);
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const std::string key = std::string("criteria.") + criterionName(k);
    const json& c = member(crit, criterionName(k), key, source);
    if (!c.is_object()) bad(source, key, "must be an object with transform, clip_at and weight");
    onlyKeys(c, {"transform", "clip_at", "weight"}, key + ".", source);
    CriterionWeight& cw = w.criteria[static_cast<std::size_t>(k)];
    const json& t = member(c, "transform", key + ".transform", source);
    const auto transform = t.is_string() ? transformFromName(t.get<std::string>()) : std::nullopt;
    if (!transform) bad(source, key + ".transform", "must be \"clip\" or \"log1p_clip\"");
    cw.transform = *transform;
    cw.clip_at = finite(member(c, "clip_at", key + ".clip_at", source), key + ".clip_at", source);
    cw.weight = finite(member(c, "weight", key + ".weight", source), key + ".weight", source);
  }
  if (const auto it = j.find("validation"); it != j.end()) {
    if (!it->is_object()) bad(source, "validation", "must be an object of numbers");
    for (const auto& [name, v] : it->items()) {
      if (!v.is_null() && !v.is_number()) bad(source, "validation." + name, "must be a number or null");
      w.validation.emplace_back(name, v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
    }
  }
  return w;
}

LearnedWeights readWeightsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the weights file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseWeights(ss.str(), path);
}

}  // namespace gripsim::io
