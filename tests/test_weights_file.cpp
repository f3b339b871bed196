#include "gripsim/io/weights_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gripsim/error.hpp"
#include "temp_dir.hpp"

using namespace gripsim;

namespace {
LearnedWeights sample() {
  LearnedWeights w;
  w.campaign = "reference";
  w.clip_level = 0.99;
  w.intercept = 5.771683920912;
  for (int k = 0; k < kNumQualityCriteria; ++k)
    w.criteria[static_cast<std::size_t>(k)] = {k < 5 ? Transform::Log1pClip : Transform::Clip, 0.1 + k / 3.0,
                                               k == C4 ? -1.0737597593579966 : 1 / (1.0 + k)};
  w.validation = {{"nested_loso_auc", 0.894438}, {"sum_auc", std::nan("")}};
  return w;
}

std::string problemOf(const std::string& text) {
  try {
    (void)io::parseWeights(text, "w.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "w.json");
    return e.problem();
  }
  return "";
}
}  // namespace

TEST(WeightsFile, RoundTripsEveryNumberExactly) {
  const LearnedWeights w = sample();
  const LearnedWeights r = io::parseWeights(io::weightsJson(w), "w.json");
  EXPECT_EQ(r.campaign, w.campaign);
  EXPECT_EQ(r.clip_level, w.clip_level);
  EXPECT_EQ(r.intercept, w.intercept);
  for (std::size_t k = 0; k < w.criteria.size(); ++k) {
    EXPECT_EQ(r.criteria[k].transform, w.criteria[k].transform);
    EXPECT_EQ(r.criteria[k].clip_at, w.criteria[k].clip_at);
    EXPECT_EQ(r.criteria[k].weight, w.criteria[k].weight);
  }
  ASSERT_EQ(r.validation.size(), 2u);
  EXPECT_EQ(r.validation[0], w.validation[0]);
  EXPECT_EQ(r.validation[1].first, "sum_auc");
  EXPECT_TRUE(std::isnan(r.validation[1].second));  // written as null
  // The same model, so the same probability.
  CriteriaValues v;
  v.fill(0.5);
  EXPECT_EQ(learnedProbability(r, v), learnedProbability(w, v));
}

TEST(WeightsFile, WritesTheDocumentedLayoutInOrder) {
  const std::string text = io::weightsJson(sample());
  std::size_t last = 0;
  for (const char* key : {"\"format\": \"gripsim-weights 1\"", "\"campaign\": \"reference\"", "\"model\"",
                          "\"clip_level\"", "\"intercept\"", "\"criteria\"", "\"c1\"", "\"s4\"", "\"validation\""}) {
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_GT(at, last) << key;
    last = at;
  }
}

TEST(WeightsFile, NamesTheKeyThatIsWrongMissingOrUnknown) {
  const std::string base = io::weightsJson(sample());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(problemOf(with("\"campaign\": \"reference\",", "")), "key 'campaign': missing");
  EXPECT_EQ(problemOf(with("\"log1p_clip\"", "\"log\"")), "key 'criteria.c1.transform': must be \"clip\" or \"log1p_clip\"");
  EXPECT_EQ(problemOf(with("\"s4\"", "\"g1\"")), "key 'criteria.g1': unknown key");
  EXPECT_EQ(problemOf(with("\"clip_level\": 0.99", "\"clip_level\": -0.5")), "key 'clip_level': must be in [0, 1]");
  EXPECT_EQ(problemOf(with("\"intercept\": 5.771683920912", "\"intercept\": \"5\"")),
            "key 'intercept': must be a finite number");
  EXPECT_EQ(problemOf("{\"format\": 1}").rfind("key 'format': must be", 0), 0u);
  EXPECT_EQ(problemOf("{not json").rfind("not a weights file: invalid JSON at byte", 0), 0u);
  EXPECT_EQ(problemOf("[1, 2]"), "not a weights file: not a JSON object");
}

TEST(WeightsFile, AMissingFileIsAnInputError) {
  const auto dir = gripsim::testing::processTempDir() / "weights_file";
  std::filesystem::create_directories(dir);
  EXPECT_THROW((void)io::readWeightsFile((dir / "none.json").string()), InputError);
  {
    std::ofstream f(dir / "w.json");
    f << io::weightsJson(sample());
  }
  EXPECT_EQ(io::readWeightsFile((dir / "w.json").string()).campaign, "reference");
}
