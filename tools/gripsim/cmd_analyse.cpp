// `gripsim analyse`: the analyses of thesis chapters 4.4 and 5 on one shape (correlation,
// grasp versus configuration rank, parameter changes, stability, clustering) and the
// Ferrari-Canny epsilon baseline, as readable tables, CSV files and JSON. With
// --all-builtin: Table 5.1 over every built-in shape, with the average column.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "gripsim/analysis.hpp"
#include "gripsim/epsilon.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"
#include "options.hpp"
#include "output.hpp"

namespace gripsim::cli {

namespace {

using nlohmann::json;

struct AnalyseOptions {
  ShapeOptions shape;
  std::string out_dir;
  std::uint64_t seed = 1;
  std::string format = "text";
  bool all_builtin = false;
  int top = 10;
  int trials = 20;
};

struct ShapeAnalysis {
  Ranking ranking;
  CorrelationTable correlation;
  GraspConfigSummary summary;
  ClusterResult grasp_clusters, config_clusters;
  ParameterChangeTable parameters;
  StabilityResult stability;
  std::vector<Epsilon> config_epsilon;  // by configuration id
  std::vector<Epsilon> grasp_epsilon;   // by grasp id
  double quality_vs_epsilon = 0;        // Spearman, configuration quality vs epsilon L1
};

ShapeAnalysis analyse(Ranking ranking, const AnalyseOptions& o, bool full) {
  ShapeAnalysis a;
  a.ranking = std::move(ranking);
  const Ranking& r = a.ranking;
  a.summary = graspConfigSummary(r);
  a.grasp_clusters = clusterGrasps(r);
  a.config_clusters = clusterConfigurations(r);
  if (!full) return a;
  a.correlation = criteriaCorrelation(r);
  a.parameters = parameterChanges(r, thesisParameterVariants(r.params), o.top);
  StabilityParams sp;
  sp.trials = o.trials;
  sp.seed = o.seed;
  a.stability = stabilityAnalysis(r, sp);
  const double mu = r.params.criteria.mu;
  std::vector<double> quality, eps;
  for (const auto& c : r.configs) {
    a.config_epsilon.push_back(configurationEpsilon(c.config, r.contour, mu));
    quality.push_back(c.quality);
    eps.push_back(a.config_epsilon.back().l1);
  }
  for (const auto& g : r.grasps) a.grasp_epsilon.push_back(graspEpsilon(g.grasp, r.contour, mu));
  a.quality_vs_epsilon = spearmanCorrelation(quality, eps);
  return a;
}

// ---- formatting -------------------------------------------------------------------------

// Tables: fixed decimals, "-" where undefined. CSV: ten significant digits, empty where undefined.
std::string fixed(double v, int decimals) { return std::isnan(v) ? "-" : formatFixed(v, decimals); }
std::string analysisCsv(double v) { return std::isfinite(v) ? formatSignificant(v, 10) : ""; }
// The parameters in the text: six significant digits.
std::string param(double v) { return formatSignificant(v, 6); }
json jsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A plain aligned table: first column left-aligned, the others right-aligned.
std::string alignTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows)
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (width.size() <= j) width.push_back(0);
      width[j] = std::max(width[j], row[j].size());
    }
  std::ostringstream s;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (j == 0) line += row[j] + std::string(width[0] - row[j].size(), ' ');
      else line += "  " + std::string(width[j] - row[j].size(), ' ') + row[j];
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    s << line << "\n";
  }
  return s.str();
}

// The thesis's lower-triangle layout (4.4.1): criteria rows up to the diagonal, then the
// overall quality "Cf" against every criterion.
std::string lowerTriangle(const CorrelationTable& t, const Eigen::MatrixXd& m) {
  const int n = int(t.names.size()) - 1;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{""};
  for (int j = 0; j < n; ++j) header.push_back(t.names[j]);
  rows.push_back(header);
  for (int i = 0; i <= n; ++i) {
    std::vector<std::string> row{t.names[i]};
    for (int j = 0; j <= std::min(i, n - 1); ++j) row.push_back(fixed(m(i, j), 2));
    rows.push_back(row);
  }
  return alignTable(rows);
}

std::string summaryText(const ShapeAnalysis& a) {
  const auto& s = a.summary;
  const auto& g = a.grasp_clusters;
  const auto& c = a.config_clusters;
  return alignTable({
      {"Number of grasps (with configurations)", std::to_string(s.grasps)},
      {"Grasps without configurations", std::to_string(s.grasps_without_configs)},
      {"Number of configurations", std::to_string(s.configs)},
      {"Average config. per grasp", fixed(s.configs_per_grasp, 1)},
      {"grasp rk vs first config. rk", fixed(s.rank_vs_best_config, 2)},
      {"grasp rk vs average config. rk", fixed(s.rank_vs_average_config, 2)},
      {"grasp rk vs number of config.", fixed(s.rank_vs_config_count, 2)},
      {"chain clusters of grasps", std::to_string(g.num_clusters)},
      {"local minima of grasps (thesis: grasp clusters)", std::to_string(g.num_minima)},
      {"percentage on grasps", fixed(g.minima_percent, 1)},
      {"chain clusters of configurations", std::to_string(c.num_clusters)},
      {"local minima of configurations (thesis: config. clusters)", std::to_string(c.num_minima)},
      {"percentage on config.", fixed(c.minima_percent, 1)},
  });
}

// Table 5.2's layout: one group of (Rank, Quality) per parameter variant, labelled above.
std::string parametersText(const ShapeAnalysis& a) {
  const auto& t = a.parameters;
  std::vector<std::size_t> width;
  for (const auto& l : t.labels) width.push_back(std::max<std::size_t>(l.size(), 15));
  auto pad = [](const std::string& s, std::size_t w, bool right) {
    const std::string fill(w > s.size() ? w - s.size() : 0, ' ');
    return right ? fill + s : s + fill;
  };
  std::ostringstream s;
  s << "config ";
  for (std::size_t v = 0; v < t.labels.size(); ++v) s << "  " << pad(t.labels[v], width[v], false);
  s << "\n" << "id     ";
  for (std::size_t v = 0; v < t.labels.size(); ++v) s << "  " << pad("Rank  Quality", width[v], false);
  s << "\n";
  for (std::size_t i = 0; i < t.config_ids.size(); ++i) {
    s << pad(std::to_string(t.config_ids[i]), 7, false);
    for (std::size_t v = 0; v < t.labels.size(); ++v) {
      const std::string cell = pad(t.rank[v][i] > 0 ? std::to_string(t.rank[v][i]) : "gone", 4, true) +
                               "  " + pad(fixed(t.quality[v][i], 2), 7, true);
      s << "  " << pad(cell, width[v], false);
    }
    s << "\n";
  }
  // No trailing blanks: strip each line's padding.
  std::string out, line;
  std::istringstream in(s.str());
  while (std::getline(in, line)) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string stabilityText(const ShapeAnalysis& a, int top) {
  std::vector<std::vector<std::string>> rows{
      {"Original", "Original", "Average", "Average", "Worst Qlt", "Worst %", "Worst", "Average %", "Trials"},
      {"Rank", "Quality", "Rank", "Quality", "Change", "Qlt Change", "Rank", "Qlt Change", "present"}};
  const auto& st = a.stability;
  for (int i = 0; i < std::min<int>(top, int(st.rows.size())); ++i) {
    const auto& w = st.rows[i];
    rows.push_back({std::to_string(w.original_rank), fixed(w.original_quality, 2),
                    std::to_string(w.average_rank), fixed(w.average_quality, 2),
                    fixed(w.worst_change, 2), fixed(w.worst_percent_change, 2),
                    w.trials_present > 0 ? std::to_string(w.worst_rank) : "-",
                    fixed(w.average_abs_percent_change, 2), std::to_string(w.trials_present)});
  }
  return alignTable(rows);
}

std::string epsilonText(const ShapeAnalysis& a, int top) {
  const Ranking& r = a.ranking;
  std::vector<std::vector<std::string>> rows{{"Rank", "config", "quality", "epsilon L1", "epsilon Linf"}};
  for (int i = 0; i < std::min<int>(top, int(r.config_order.size())); ++i) {
    const int id = r.config_order[i];
    rows.push_back({std::to_string(i + 1), std::to_string(id), fixed(r.configs[id].quality, 2),
                    fixed(a.config_epsilon[id].l1, 4), fixed(a.config_epsilon[id].linf, 4)});
  }
  return alignTable(rows);
}

std::string fullText(const ShapeAnalysis& a, const AnalyseOptions& o) {
  const Ranking& r = a.ranking;
  std::ostringstream s;
  s << "Shape " << r.contour.name << ": " << r.contour.vertices.size() << " vertices, area "
    << fixed(r.contour.area_mm2, 0) << " mm2; " << r.regions.size() << " regions, " << r.grasps.size()
    << " grasps, " << r.configs.size() << " configurations\n";
  s << "Parameters: mu = " << param(r.params.criteria.mu) << ", pos. err. = " << param(r.params.criteria.pos_error_mm)
    << " mm, object weight = " << param(r.params.criteria.weight) << "\n\n";
  s << "Correlation of the criteria and the overall configuration quality Cf (thesis 4.4.1)\n"
    << "Pearson on values (" << a.correlation.samples << " configurations; - = constant criterion):\n"
    << lowerTriangle(a.correlation, a.correlation.pearson) << "\nSpearman on ranks:\n"
    << lowerTriangle(a.correlation, a.correlation.spearman) << "\n";
  s << "Grasp rank versus configuration rank and clustering (thesis 5.2, 5.6; Table 5.1)\n"
    << summaryText(a) << "\n";
  s << "Effect of parameter changes on the best configurations (thesis 5.4, Table 5.2)\n"
    << parametersText(a) << "\n";
  const auto& st = a.stability;
  s << "Stability (thesis 5.5, Tables 5.3-5.5): " << st.trials << " trials, seed " << o.seed
    << ", focus displaced at most " << fixed(st.max_displacement_mm, 2) << " mm\n"
    << stabilityText(a, o.top) << "configurations that disappeared in some trial: " << st.disappeared
    << "; new configurations that appeared: " << st.appeared << "\n\n";
  s << "Ferrari-Canny epsilon (wrench space fx, fy, torque / " << fixed(characteristicLengthMm(r.contour), 1)
    << " mm; mu = " << param(r.params.criteria.mu) << ")\n"
    << epsilonText(a, o.top) << "Spearman correlation of configuration quality and epsilon L1: "
    << fixed(a.quality_vs_epsilon, 2) << " (negative: the criteria agree with epsilon)\n";
  return s.str();
}

json clustersJson(const ClusterResult& c) {
  return {{"chain_clusters", c.num_clusters}, {"local_minima", c.num_minima},
          {"minima_percent", c.minima_percent}, {"ids", c.ids},
          {"cluster", c.cluster}, {"local_minimum", c.local_minimum}};
}

json summaryJson(const ShapeAnalysis& a) {
  const auto& s = a.summary;
  return {{"grasps", s.grasps},
          {"grasps_without_configs", s.grasps_without_configs},
          {"configs", s.configs},
          {"configs_per_grasp", s.configs_per_grasp},
          {"rank_vs_best_config", jsonNumber(s.rank_vs_best_config)},
          {"rank_vs_average_config", jsonNumber(s.rank_vs_average_config)},
          {"rank_vs_config_count", jsonNumber(s.rank_vs_config_count)},
          {"grasp_clusters", clustersJson(a.grasp_clusters)},
          {"config_clusters", clustersJson(a.config_clusters)}};
}

json matrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(jsonNumber(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

json fullJson(const ShapeAnalysis& a, const AnalyseOptions& o) {
  const Ranking& r = a.ranking;
  json j;
  j["shape"] = r.contour.name;
  j["parameters"] = {{"mu", r.params.criteria.mu},
                     {"pos_error_mm", r.params.criteria.pos_error_mm},
                     {"weight", r.params.criteria.weight},
                     {"seed", o.seed},
                     {"trials", o.trials}};
  j["correlation"] = {{"names", a.correlation.names},
                      {"pearson", matrixJson(a.correlation.pearson)},
                      {"spearman", matrixJson(a.correlation.spearman)}};
  j["summary"] = summaryJson(a);
  json params = json::array();
  for (std::size_t v = 0; v < a.parameters.labels.size(); ++v) {
    json ranks = json::array(), qualities = json::array();
    for (std::size_t i = 0; i < a.parameters.config_ids.size(); ++i) {
      ranks.push_back(a.parameters.rank[v][i]);
      qualities.push_back(jsonNumber(a.parameters.quality[v][i]));
    }
    params.push_back({{"label", a.parameters.labels[v]}, {"rank", ranks}, {"quality", qualities}});
  }
  j["parameter_changes"] = {{"config_ids", a.parameters.config_ids}, {"variants", params}};
  json rows = json::array();
  for (const auto& w : a.stability.rows)
    rows.push_back({{"config_id", w.config_id},
                    {"original_rank", w.original_rank},
                    {"original_quality", w.original_quality},
                    {"average_rank", w.average_rank},
                    {"average_quality", jsonNumber(w.average_quality)},
                    {"worst_change", jsonNumber(w.worst_change)},
                    {"worst_percent_change", jsonNumber(w.worst_percent_change)},
                    {"worst_rank", w.worst_rank},
                    {"average_abs_percent_change", jsonNumber(w.average_abs_percent_change)},
                    {"trials_present", w.trials_present}});
  j["stability"] = {{"trials", a.stability.trials},
                    {"max_displacement_mm", a.stability.max_displacement_mm},
                    {"disappeared", a.stability.disappeared},
                    {"appeared", a.stability.appeared},
                    {"configs_per_trial", a.stability.configs_per_trial},
                    {"rows", rows}};
  json eps = json::array();
  for (int id : r.config_order)
    eps.push_back({{"config_id", id}, {"rank", r.configs[id].rank}, {"quality", r.configs[id].quality},
                   {"epsilon_l1", a.config_epsilon[id].l1}, {"epsilon_linf", a.config_epsilon[id].linf}});
  j["epsilon"] = {{"characteristic_length_mm", characteristicLengthMm(r.contour)},
                  {"quality_vs_epsilon_l1_spearman", jsonNumber(a.quality_vs_epsilon)},
                  {"configs", eps}};
  return j;
}

// ---- files ------------------------------------------------------------------------------

std::filesystem::path makeOutDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir, "cannot create the output directory");
  return dir;
}

void writeFile(const std::filesystem::path& path, const std::string& text) { io::writeFileAtomic(path.string(), text); }

using Rows = std::vector<std::vector<std::string>>;

// A CSV file of a header and rows of formatted cells.
void writeCsv(const std::filesystem::path& path, const std::vector<std::string>& header, const Rows& rows) {
  std::ostringstream s;
  io::writeCsvRow(s, header);
  for (const auto& row : rows) io::writeCsvRow(s, row);
  writeFile(path, s.str());
}

std::string str(long v) { return std::to_string(v); }

void writeCorrelationCsv(const std::filesystem::path& path, const CorrelationTable& t, const Eigen::MatrixXd& m) {
  std::vector<std::string> header{"criterion"};
  header.insert(header.end(), t.names.begin(), t.names.end());
  Rows rows;
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<std::string> row{t.names[i]};
    for (int j = 0; j < m.cols(); ++j) row.push_back(analysisCsv(m(i, j)));
    rows.push_back(row);
  }
  writeCsv(path, header, rows);
}

void writeCsvs(const std::filesystem::path& dir, const ShapeAnalysis& a) {
  const Ranking& r = a.ranking;
  writeCorrelationCsv(dir / "correlation_pearson.csv", a.correlation, a.correlation.pearson);
  writeCorrelationCsv(dir / "correlation_spearman.csv", a.correlation, a.correlation.spearman);
  const auto& s = a.summary;
  writeCsv(dir / "summary.csv",
           {"shape", "grasps", "grasps_without_configs", "configs", "configs_per_grasp", "rank_vs_best_config",
            "rank_vs_average_config", "rank_vs_config_count", "grasp_chain_clusters", "grasp_minima",
            "grasp_minima_percent", "config_chain_clusters", "config_minima", "config_minima_percent"},
           {{r.contour.name, str(s.grasps), str(s.grasps_without_configs), str(s.configs),
             analysisCsv(s.configs_per_grasp), analysisCsv(s.rank_vs_best_config), analysisCsv(s.rank_vs_average_config),
             analysisCsv(s.rank_vs_config_count), str(a.grasp_clusters.num_clusters), str(a.grasp_clusters.num_minima),
             analysisCsv(a.grasp_clusters.minima_percent), str(a.config_clusters.num_clusters),
             str(a.config_clusters.num_minima), analysisCsv(a.config_clusters.minima_percent)}});
  Rows rows;
  const auto& t = a.parameters;
  for (std::size_t v = 0; v < t.labels.size(); ++v)
    for (std::size_t i = 0; i < t.config_ids.size(); ++i)
      rows.push_back({t.labels[v], str(t.config_ids[i]), str(long(i + 1)), str(t.rank[v][i]), analysisCsv(t.quality[v][i])});
  writeCsv(dir / "parameters.csv", {"variant", "config_id", "original_rank", "rank", "quality"}, rows);
  rows.clear();
  for (const auto& w : a.stability.rows)
    rows.push_back({str(w.config_id), str(w.original_rank), analysisCsv(w.original_quality), str(w.average_rank),
                    analysisCsv(w.average_quality), analysisCsv(w.worst_change), analysisCsv(w.worst_percent_change),
                    str(w.worst_rank), analysisCsv(w.average_abs_percent_change), str(w.trials_present)});
  writeCsv(dir / "stability.csv",
           {"config_id", "original_rank", "original_quality", "average_rank", "average_quality", "worst_change",
            "worst_percent_change", "worst_rank", "average_abs_percent_change", "trials_present"},
           rows);
  rows.clear();
  for (std::size_t i = 0; i < a.config_clusters.ids.size(); ++i) {
    const auto& c = r.configs[a.config_clusters.ids[i]];
    rows.push_back({str(c.config.id), str(c.rank), str(c.config.regions[0]), str(c.config.regions[1]),
                    str(c.config.regions[2]), analysisCsv(c.quality), str(a.config_clusters.cluster[i]),
                    str(a.config_clusters.local_minimum[i])});
  }
  writeCsv(dir / "clusters_configurations.csv",
           {"config_id", "rank", "f1_region", "f2_region", "thumb_region", "quality", "chain_cluster", "local_minimum"},
           rows);
  rows.clear();
  for (std::size_t i = 0; i < a.grasp_clusters.ids.size(); ++i) {
    const auto& g = r.grasps[a.grasp_clusters.ids[i]];
    rows.push_back({str(g.grasp.id), str(g.rank), str(g.grasp.regions[0]), str(g.grasp.regions[1]),
                    str(g.grasp.regions[2]), analysisCsv(g.quality), str(a.grasp_clusters.cluster[i]),
                    str(a.grasp_clusters.local_minimum[i])});
  }
  writeCsv(dir / "clusters_grasps.csv",
           {"grasp_id", "rank", "region_a", "region_b", "region_c", "quality", "chain_cluster", "local_minimum"}, rows);
  rows.clear();
  for (int id : r.config_order)
    rows.push_back({"configuration", str(id), str(r.configs[id].rank), analysisCsv(r.configs[id].quality),
                    analysisCsv(a.config_epsilon[id].l1), analysisCsv(a.config_epsilon[id].linf)});
  for (int id : r.grasp_order)
    rows.push_back({"grasp", str(id), str(r.grasps[id].rank), analysisCsv(r.grasps[id].quality),
                    analysisCsv(a.grasp_epsilon[id].l1), analysisCsv(a.grasp_epsilon[id].linf)});
  writeCsv(dir / "epsilon.csv", {"kind", "id", "rank", "quality", "epsilon_l1", "epsilon_linf"}, rows);
}

// ---- Table 5.1 over the built-in shapes ---------------------------------------------------

void runAllBuiltin(const AnalyseOptions& o) {
  std::vector<std::string> names;
  std::vector<ShapeAnalysis> all;
  for (const auto& name : io::builtinShapeNames()) {
    ShapeOptions so = o.shape;
    so.shape = name;
    names.push_back(name);
    all.push_back(analyse(loadAndRank(so), o, false));
  }
  // One row per measure, one column per shape, then the average over shapes where defined.
  using Getter = double (*)(const ShapeAnalysis&);
  struct Measure {
    const char* label;
    const char* csv;
    int decimals;
    Getter get;
  };
  const std::vector<Measure> measures{
      {"Number of grasps", "grasps", 0, [](const ShapeAnalysis& a) { return double(a.summary.grasps); }},
      {"Number of configurations", "configs", 0, [](const ShapeAnalysis& a) { return double(a.summary.configs); }},
      {"Average config. per grasp", "configs_per_grasp", 1, [](const ShapeAnalysis& a) { return a.summary.configs_per_grasp; }},
      {"grasp rk vs first config. rk", "rank_vs_best_config", 2, [](const ShapeAnalysis& a) { return a.summary.rank_vs_best_config; }},
      {"grasp rk vs average config. rk", "rank_vs_average_config", 2, [](const ShapeAnalysis& a) { return a.summary.rank_vs_average_config; }},
      {"grasp rk vs number of config.", "rank_vs_config_count", 2, [](const ShapeAnalysis& a) { return a.summary.rank_vs_config_count; }},
      {"number of grasp clusters", "grasp_minima", 0, [](const ShapeAnalysis& a) { return double(a.grasp_clusters.num_minima); }},
      {"percentage on grasps", "grasp_minima_percent", 1, [](const ShapeAnalysis& a) { return a.grasp_clusters.minima_percent; }},
      {"number of config. clusters", "config_minima", 0, [](const ShapeAnalysis& a) { return double(a.config_clusters.num_minima); }},
      {"percentage on config.", "config_minima_percent", 1, [](const ShapeAnalysis& a) { return a.config_clusters.minima_percent; }},
  };
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{"SHAPE"};
  for (const auto& n : names) header.push_back(n);
  header.push_back("average");
  rows.push_back(header);
  std::vector<std::string> csv_header{"measure"};
  csv_header.insert(csv_header.end(), names.begin(), names.end());
  csv_header.push_back("average");
  Rows csv;
  json j = json::object();
  for (std::size_t k = 0; k < names.size(); ++k) j[names[k]] = summaryJson(all[k]);
  for (const auto& m : measures) {
    std::vector<std::string> row{m.label}, csv_row{m.csv};
    double sum = 0;
    int defined = 0;
    for (const auto& a : all) {
      const double v = m.get(a);
      row.push_back(fixed(v, m.decimals));
      csv_row.push_back(analysisCsv(v));
      if (std::isfinite(v)) sum += v, ++defined;
    }
    const double average = defined > 0 ? sum / defined : std::nan("");
    row.push_back(fixed(average, m.decimals));
    csv_row.push_back(analysisCsv(average));
    rows.push_back(row);
    csv.push_back(csv_row);
  }
  const std::string text = "Summary of results for " + std::to_string(names.size()) +
                           " built-in shapes (thesis Table 5.1; clusters = local minima)\n" +
                           alignTable(rows);
  if (o.format == "json") std::cout << j.dump(2) << "\n";
  else std::cout << text;
  if (!o.out_dir.empty()) {
    const auto dir = makeOutDir(o.out_dir);
    writeFile(dir / "table_5_1.txt", text);
    writeCsv(dir / "table_5_1.csv", csv_header, csv);
    writeFile(dir / "table_5_1.json", j.dump(2) + "\n");
  }
}

void run(const AnalyseOptions& o) {
  if (o.top < 1) throw InputError("--top", "must be at least 1");
  StabilityParams sp;
  sp.trials = o.trials;
  if (const std::string problem = sp.validate(); !problem.empty()) throw InputError("--trials", problem);
  if (o.all_builtin) return runAllBuiltin(o);
  if (o.shape.shape.empty()) throw InputError("command line", "analyse needs a SHAPE or --all-builtin");
  Ranking ranking = loadAndRank(o.shape);
  if (ranking.configs.empty()) {  // an answer, not bad input (output.hpp): the counts and why, exit 0
    const Contour& c = ranking.contour;
    if (o.format == "json") {
      const json j = {{"shape", c.name},          {"vertices", c.vertices.size()},
                      {"area_mm2", c.area_mm2},   {"regions", ranking.regions.size()},
                      {"grasps", ranking.grasps.size()}, {"configurations", 0},
                      {"note", kNoFeasibleConfiguration}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "Shape " << c.name << ": " << c.vertices.size() << " vertices, area " << fixed(c.area_mm2, 0)
                << " mm2; " << ranking.regions.size() << " regions, " << ranking.grasps.size()
                << " grasps, 0 configurations\n"
                << kNoFeasibleConfiguration << "\n";
    }
    return;
  }
  const ShapeAnalysis a = analyse(std::move(ranking), o, true);
  const std::string text = fullText(a, o);
  const json j = fullJson(a, o);
  if (o.format == "json") std::cout << j.dump(2) << "\n";
  else std::cout << text;
  if (!o.out_dir.empty()) {
    const auto dir = makeOutDir(o.out_dir);
    writeCsvs(dir, a);
    writeFile(dir / "analysis.txt", text);
    writeFile(dir / "analysis.json", j.dump(2) + "\n");
  }
}

}  // namespace

void addAnalyseCommand(CLI::App& app) {
  auto opts = std::make_shared<AnalyseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "analyse", "correlation, grasp vs configuration rank, parameter, stability, clustering and epsilon tables");
  addShapeOptions(*cmd, opts->shape);
  cmd->get_option("SHAPE")->required(false);
  cmd->add_option("--out", opts->out_dir, "directory for the CSV, text and JSON files");
  cmd->add_option("--seed", opts->seed, "seed of the stability trials")->capture_default_str();
  cmd->add_option("--trials", opts->trials, "number of stability trials")->capture_default_str();
  cmd->add_option("--top", opts->top, "rows of the parameter, stability and epsilon tables")
      ->capture_default_str();
  cmd->add_option("--format", opts->format, "what to print: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_flag("--all-builtin", opts->all_builtin,
                "Table 5.1 (grasp vs configuration rank, clustering) over every built-in shape");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace gripsim::cli
