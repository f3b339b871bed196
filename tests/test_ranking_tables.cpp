// The columns of configurations.csv (ranking_tables.cpp) are enough to check the file: S3, S4
// and G1 of every configuration of every built-in shape are recomputed here from the CSV
// alone (each finger's region end points, region curvature and inward normal, its contact),
// with the thesis's formulas written out again (table 4.2; S3 with docs/design.md's 0.001 mm
// floor), not through the library. `rank --json` carries the same rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "file_util.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLambdaMm = 2.0;  // rank's default --pos-error-mm

struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  double num(std::size_t row, const std::string& col) const {
    const auto it = rows.at(row).find(col);
    if (it == rows.at(row).end()) throw std::runtime_error("no column " + col);
    return std::stod(it->second);
  }
};

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

Csv readCsv(const fs::path& p) {
  std::stringstream in(slurp(p));
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = splitComma(line);
  while (std::getline(in, line)) {
    const auto cells = splitComma(line);
    if (cells.size() != csv.header.size()) throw std::runtime_error("ragged row in " + p.string() + ": " + line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < cells.size(); ++k) row[csv.header[k]] = cells[k];
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::vector<std::string> builtinShapes() {
  const fs::path out = gripsim::testing::processTempDir() / "shapes.txt";
  EXPECT_EQ(run(std::string(GRIPSIM_EXE) + " shapes >" + out.string()), 0);
  std::vector<std::string> names;
  std::stringstream in(slurp(out));
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::string name;
    if (l >> name) names.push_back(name);
  }
  return names;
}

const char* const kFinger[3] = {"f1", "f2", "thumb"};

// The file keeps six decimals: a coordinate is off by up to 5e-7 mm, an angle by 5e-7 deg. The
// recomputed values may differ by what that rounding propagates to (first order, doubled):
// S3 near a region's end and G1 of forces near a half plane are ill-conditioned.
constexpr double kMmRounding = 5e-7;
constexpr double kRadRounding = 5e-7 * kPi / 180;

struct Recomputed {
  double s3 = 0, s4 = 0, g1 = 0;
  double s3_tolerance = 2e-6, s4_tolerance = 4e-6, g1_tolerance = 2e-6;
};

// Thesis table 4.2 from the CSV's columns only.
Recomputed recompute(const Csv& csv, std::size_t i) {
  Recomputed r;
  double curvature_sum = 0;
  std::vector<double> normal_rad;
  for (const char* f : kFinger) {
    const std::string F = f;
    const double cx = csv.num(i, "contact_" + F + "_x_mm"), cy = csv.num(i, "contact_" + F + "_y_mm");
    for (const char* end : {"a", "b"}) {
      const double ex = csv.num(i, "region_" + F + "_" + end + "_x_mm");
      const double ey = csv.num(i, "region_" + F + "_" + end + "_y_mm");
      const double d = std::max(std::hypot(cx - ex, cy - ey), 1e-3);
      if (d < kLambdaMm) {
        r.s3 += kLambdaMm / d - 1;  // S3: contacts nearer than lambda to an end
        if (d > 1e-3) r.s3_tolerance += 2 * (kLambdaMm / (d * d)) * (4 * kMmRounding);
      }
    }
    curvature_sum += csv.num(i, "curvature_" + F);
    normal_rad.push_back(csv.num(i, "normal_" + F + "_deg") * kPi / 180);
  }
  r.s4 = 1 - curvature_sum;  // S4: 1 minus the sum of the three regions' curvatures
  if (csv.num(i, "two_finger") != 0) {
    r.g1 = 0;  // G1 is 0 for the virtual two-finger grasps
  } else {
    // G1: the angles phi_i between consecutive ideal forces, (pi/3)^3 / prod(pi - phi_i) - 1.
    std::sort(normal_rad.begin(), normal_rad.end());
    const double phi[3] = {normal_rad[1] - normal_rad[0], normal_rad[2] - normal_rad[1],
                           2 * kPi - (normal_rad[2] - normal_rad[0])};
    double prod = 1, sensitivity = 0;
    for (double p : phi) {
      prod *= kPi - p;
      sensitivity += 2 * kRadRounding / (kPi - p);  // d log(G1 + 1) per phi_i, two angles each
    }
    r.g1 = std::pow(kPi / 3, 3) / prod - 1;
    r.g1_tolerance += 2 * (r.g1 + 1) * sensitivity;
  }
  return r;
}


}  // namespace

TEST(RankingTables, S3S4G1RecomputedFromConfigurationsCsvOfEveryBuiltinShape) {
  const auto shapes = builtinShapes();
  ASSERT_GE(shapes.size(), 10u);
  int checked = 0, two_finger = 0, with_margin = 0, curved = 0;
  double max_g1_tolerance = 0;
  for (const std::string& shape : shapes) {
    const fs::path dir = gripsim::testing::processTempDir() / ("rank_" + shape);
    ASSERT_EQ(run(std::string(GRIPSIM_EXE) + " rank " + shape + " --out " + dir.string() + " >/dev/null"), 0) << shape;
    const Csv csv = readCsv(dir / "configurations.csv");
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      const std::string what = shape + " config " + csv.rows[i].at("config_id");
      const Recomputed r = recompute(csv, i);
      EXPECT_NEAR(r.s3, csv.num(i, "s3"), r.s3_tolerance) << what << " s3";
      EXPECT_NEAR(r.s4, csv.num(i, "s4"), r.s4_tolerance) << what << " s4";
      EXPECT_NEAR(r.g1, csv.num(i, "g1"), r.g1_tolerance) << what << " g1";
      max_g1_tolerance = std::max(max_g1_tolerance, r.g1_tolerance / (1 + r.g1));
      ++checked;
      two_finger += csv.num(i, "two_finger") != 0;
      with_margin += csv.num(i, "s3") > 0;
      curved += std::abs(csv.num(i, "s4") - 1) > 1e-3;
    }
  }
  // The check means something: every kind of case occurs.
  EXPECT_GT(checked, 300);
  EXPECT_GT(two_finger, 5);
  EXPECT_GT(with_margin, 20);
  EXPECT_GT(curved, 50);
  EXPECT_LT(max_g1_tolerance, 1e-3);  // the tolerance stays a rounding's, never a blank cheque
}

TEST(RankingTables, RankJsonCarriesTheCsvRows) {
  const fs::path dir = gripsim::testing::processTempDir() / "rank_json";
  const fs::path json_path = gripsim::testing::processTempDir() / "rank_duck.json";
  ASSERT_EQ(run(std::string(GRIPSIM_EXE) + " rank duck --json --out " + dir.string() + " >" + json_path.string()), 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(json_path));
  const Csv csv = readCsv(dir / "configurations.csv");
  ASSERT_EQ(j.at("configurations").size(), csv.rows.size());
  ASSERT_EQ(j.at("counts").at("configurations").get<std::size_t>(), csv.rows.size());
  EXPECT_EQ(j.at("best").at("config_id").get<int>(), std::stoi(csv.rows[0].at("config_id")));
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = j["configurations"][i];
    for (const std::string& col : csv.header)
      EXPECT_NEAR(row.at(col).get<double>(), csv.num(i, col), 6e-7) << "row " << i << " " << col;
  }
  const Csv grasps = readCsv(dir / "grasps.csv");
  EXPECT_EQ(j.at("grasps").size(), grasps.rows.size());
}
