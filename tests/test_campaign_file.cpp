// Campaign files: parsing, located errors, condition grids and draws, canonical text, trial
// keys, seeds, configuration selection and shards.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>


#include "campaign_fakes.hpp"
#include "mesh_fixtures.hpp"
#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/io/weights_file.hpp"
#include "temp_dir.hpp"

using namespace gripsim;
using namespace gripsim::campaign;
using physics::EngineKind;
namespace fs = std::filesystem;

namespace {

Campaign parse(const std::string& text, const std::string& dir = ".") {
  return parseCampaign(text, "t.yaml", dir);
}

// The InputError message parse() throws, or "" when it does not throw.
std::string errorOf(const std::string& text, const std::string& dir = ".") {
  try {
    parse(text, dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path tempDir(const std::string& name) {
  fs::path d = gripsim::testing::processTempDir() / ("campaign_file_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeFile(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kSquare = "0 0\n60 0\n60 40\n0 40\n";

}  // namespace

TEST(CampaignFile, ReadsEverySection) {
  const Campaign c = parse(R"(
name: demo
seed: 42
shapes: [disk, square]
configurations: {top: 3, sample: 2}
selection: {mu: 0.5, pos_error_mm: 3, weight: 2}
physics: {object_height_mm: 40, solver_iterations: 30, hold_s: 0.25, thumb_torque_nm: 2.5}
conditions:
  mu: [0.3, 0.6]
  weight: [0.5, 1, 2]
  pos_error_mm: 1.5
  repeats: 2
)");
  EXPECT_EQ(c.name, "demo");
  EXPECT_EQ(c.seed, 42u);
  ASSERT_EQ(c.shapes.size(), 2u);
  EXPECT_EQ(c.shapes[0].name, "disk");
  EXPECT_EQ(c.shapes[1].source, "square");
  EXPECT_EQ(c.shapes[1].configs.top, 3);
  EXPECT_EQ(c.shapes[1].configs.sample, 2);
  EXPECT_FALSE(c.shapes[1].configs.all);
  EXPECT_DOUBLE_EQ(c.selection.criteria.mu, 0.5);
  EXPECT_DOUBLE_EQ(c.selection.criteria.pos_error_mm, 3);
  EXPECT_DOUBLE_EQ(c.selection.criteria.weight, 2);
  EXPECT_DOUBLE_EQ(c.physics.object_height_mm, 40);
  EXPECT_EQ(c.physics.solver_iterations, 30);
  EXPECT_DOUBLE_EQ(c.physics.hold_s, 0.25);
  EXPECT_DOUBLE_EQ(c.physics.thumb_torque_nm, 2.5);
  EXPECT_EQ(c.repeats, 2);
  // Grid order: mu outermost, then weight.
  ASSERT_EQ(c.conditions.size(), 6u);
  EXPECT_DOUBLE_EQ(c.conditions[0].mu, 0.3);
  EXPECT_DOUBLE_EQ(c.conditions[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(c.conditions[1].weight, 1);
  EXPECT_DOUBLE_EQ(c.conditions[3].mu, 0.6);
  EXPECT_DOUBLE_EQ(c.conditions[3].weight, 0.5);
  for (const auto& cs : c.conditions) EXPECT_DOUBLE_EQ(cs.pos_error_mm, 1.5);
}

TEST(CampaignFile, PerShapeSelectionAndAll) {
  const Campaign c = parse("shapes:\n  - disk\n  - {builtin: star, configurations: all}\n"
                           "  - {builtin: duck, configurations: {top: 1}}\n");
  ASSERT_EQ(c.shapes.size(), 3u);
  EXPECT_EQ(c.shapes[0].configs.top, 5);  // default
  EXPECT_TRUE(c.shapes[1].configs.all);
  EXPECT_EQ(c.shapes[2].configs.top, 1);
  EXPECT_EQ(c.shapes[2].configs.sample, 0);
  ASSERT_EQ(c.conditions.size(), 1u);  // no conditions section: one default set
  EXPECT_EQ(c.repeats, 1);
}

TEST(CampaignFile, BuiltinAllExpandsToEveryShape) {
  const Campaign c = parse("shapes: [{builtin: all}]\n");
  const auto names = io::builtinShapeNames();
  ASSERT_EQ(c.shapes.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(c.shapes[i].name, names[i]);
}

TEST(CampaignFile, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: fast\n"),
            "t.yaml:3: key 'mu': expected a number, a list of numbers or {uniform|normal|choice: [...]}");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: [0.3, x]\n"),
            "t.yaml:3: key 'mu': expected a number or a list of numbers");
  EXPECT_NE(errorOf("shapes: [disk]\ncolour: red\n").find("t.yaml:2: key 'colour': unknown key"), std::string::npos);
  EXPECT_NE(errorOf("shapes: [disk]\nphysics:\n  hold: 1\n").find("t.yaml:3: key 'hold': unknown key in 'physics'"),
            std::string::npos);
  EXPECT_EQ(errorOf("shapes: [disk]\nseed: -3\n"), "t.yaml:2: key 'seed': expected a non-negative integer");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions: {repeats: 0}\n"), "t.yaml:2: key 'repeats': must be at least 1");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions: {repeats: 1.5}\n"), "t.yaml:2: key 'repeats': expected an integer");
  EXPECT_EQ(errorOf("shapes: [disk]\nconfigurations: {top: 1e12}\n"), "t.yaml:2: key 'top': must be at most 1000000");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: {uniform: [0.1, 1]}\n  samples: 1000\n"
                    "  weight: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]\n"
                    "  pos_error_mm: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]\n"
                    "  yaw_error_deg: [0, 1, 2, 3]\n"),
            "t.yaml:2: key 'conditions': more than a million condition sets");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  weight: [1, -1]\n"),
            "t.yaml:3: key 'weight': value -1, which is not in (0, 100]");
  // The trial's own ranges (conditionTable), when the file is read rather than trial by trial.
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: [0.5, 12]\n"),
            "t.yaml:3: key 'mu': value 12, which is not in (0, 10)");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  yaw_error_deg: [95]\n"),
            "t.yaml:3: key 'yaw_error_deg': value 95, which is not in [0, 90] deg");
  EXPECT_EQ(errorOf("seed: 1\n"), "t.yaml: key 'shapes': missing (a list of built-in names, files or globs)");
  EXPECT_EQ(errorOf("shapes: [disk]\nseed: 1\nseed: 2\n"), "t.yaml:3: key 'seed': given twice");
  EXPECT_EQ(errorOf("shapes: [disk, disk]\n"), "t.yaml:1: key 'shapes': shape 'disk' is listed twice");
  EXPECT_NE(errorOf("shapes: [nosuchshape.txt]\n").find("t.yaml:1: key 'shapes': 'nosuchshape.txt' is neither"),
            std::string::npos);
  EXPECT_NE(errorOf("shapes: [{builtin: teapot}]\n").find("t.yaml:1: key 'builtin': 'teapot' is not a built-in"),
            std::string::npos);
  EXPECT_EQ(errorOf("shapes: [\"*.nothing\"]\n"), "t.yaml:1: key 'shapes': no file matches '*.nothing'");
  EXPECT_EQ(errorOf("shapes: [disk]\nselection: {mu: \"0.4\"}\n"), "t.yaml:2: key 'mu': expected a number");
  EXPECT_EQ(errorOf("shapes: [disk]\nphysics: {hand_urdf: nowhere.urdf}\n"),
            "t.yaml:2: key 'hand_urdf': file not found: nowhere.urdf");
  // Syntax errors keep their line.
  EXPECT_EQ(errorOf("shapes: [disk\nseed: 1\n").rfind("t.yaml:", 0), 0u);
  EXPECT_EQ(errorOf("- a\n- b\n"), "t.yaml: a campaign file is a YAML mapping (name, seed, shapes, ...)");
}

TEST(CampaignFile, InvalidParametersAreLocated) {
  // A selection value out of range is named by its own key and line.
  EXPECT_EQ(errorOf("shapes: [disk]\nselection:\n  mu: -1\n"), "t.yaml:3: key 'mu': must be in (0, 5], got -1");
  EXPECT_EQ(errorOf("shapes: [disk]\nselection: {weight: 1, min_region_mm: 0}\n"),
            "t.yaml:2: key 'min_region_mm': must be a positive number, got 0");
  const std::string phys = errorOf("shapes: [disk]\nphysics:\n  time_step_s: 0\n");
  EXPECT_EQ(phys.rfind("t.yaml:2: key 'physics': ", 0), 0u) << phys;
}

TEST(CampaignFile, FilesAndGlobsRelativeToTheCampaign) {
  const fs::path d = tempDir("glob");
  fs::create_directories(d / "shapes");
  writeFile(d / "shapes" / "b.txt", kSquare);
  writeFile(d / "shapes" / "a.txt", kSquare);
  writeFile(d / "one.contour", kSquare);
  writeFile(d / "c.yaml", "shapes:\n  - shapes/*.txt\n  - {file: one.contour}\n");
  const Campaign c = loadCampaignFile((d / "c.yaml").string());
  ASSERT_EQ(c.shapes.size(), 3u);
  EXPECT_EQ(c.shapes[0].name, "shapes/a.txt");  // glob matches sorted
  EXPECT_EQ(c.shapes[1].name, "shapes/b.txt");
  EXPECT_EQ(c.shapes[2].name, "one.contour");
  EXPECT_EQ(c.shapes[2].source, (d / "one.contour").string());
  EXPECT_EQ(c.name, "c");
  fs::remove_all(d);
}

TEST(CampaignFile, ImageScaleNeedsOneOfTwo) {
  const fs::path d = tempDir("image");
  writeFile(d / "x.png", "not really a png");
  EXPECT_EQ(errorOf("shapes:\n  - {file: x.png, mm_per_px: 0.5, size_mm: 100}\n", d.string()),
            "t.yaml:2: key 'size_mm': give either mm_per_px or size_mm, not both");
  EXPECT_EQ(errorOf("shapes:\n  - {file: x.png, mm_per_px: 0}\n", d.string()),
            "t.yaml:2: key 'mm_per_px': must be positive");
  const Campaign c = parse("shapes:\n  - {file: x.png, size_mm: 120}\n", d.string());
  EXPECT_DOUBLE_EQ(c.shapes[0].scale.size_mm, 120);
  fs::remove_all(d);
}

TEST(CampaignFile, MeshUnitAndUpAxis) {
  const fs::path d = tempDir("mesh");
  gripsim::testing::writePrismInMmAndMetres(d);
  const Campaign c = parse("shapes:\n  - {file: mm.obj}\n  - {file: m.obj, mesh_unit: m, up: y}\n", d.string());
  ASSERT_EQ(c.shapes.size(), 2u);
  EXPECT_EQ(c.shapes[1].mesh.mm_per_unit, 1000);
  EXPECT_EQ(c.shapes[1].mesh.up, 'y');
  EXPECT_EQ(c.shapes[0].mesh.mm_per_unit, 0) << "mm when not given";
  EXPECT_NE(c.canonical().find("m.obj mm_per_px=0 size_mm=0 mm_per_mesh_unit=1000 up=y configurations="),
            std::string::npos);
  EXPECT_NE(c.canonical().find("mm.obj mm_per_px=0 size_mm=0 configurations="), std::string::npos)
      << "the defaults keep older campaigns' identity";
  const std::vector<Ranking> r = rankCampaignShapes(c, 1);
  ASSERT_EQ(r[0].configs.size(), r[1].configs.size());
  for (size_t k = 0; k < r[0].config_order.size(); ++k)
    EXPECT_NEAR(r[1].configs[r[1].config_order[k]].quality, r[0].configs[r[0].config_order[k]].quality,
                1e-6 * r[0].configs[r[0].config_order[k]].quality);
  EXPECT_EQ(errorOf("shapes:\n  - {file: m.obj, mesh_unit: ft}\n", d.string()),
            "t.yaml:2: key 'mesh_unit': expected mm, cm, m or in");
  EXPECT_EQ(errorOf("shapes:\n  - {file: m.obj, up: w}\n", d.string()), "t.yaml:2: key 'up': expected x, y or z");
  fs::remove_all(d);
}

TEST(CampaignFile, ShapeHeightAndMass) {
  const fs::path d = tempDir("object");
  gripsim::testing::writePrismInMmAndMetres(d);
  const Campaign c = parse("shapes:\n  - {file: m.obj, mesh_unit: m, up: y, mass_kg: 0.066}\n"
                           "  - {builtin: disk, height_mm: 80, density_kg_m3: 700}\n  - duck\n",
                           d.string());
  ASSERT_EQ(c.shapes.size(), 3u);
  EXPECT_EQ(c.shapes[0].object.mass_kg, 0.066);
  EXPECT_EQ(c.shapes[0].object.height_mm, 0) << "the mesh's own height when not given";
  EXPECT_EQ(c.shapes[1].object.height_mm, 80);
  EXPECT_EQ(c.shapes[1].object.density_kg_m3, 700);
  EXPECT_NE(c.canonical().find("up=y mass_kg=0.066 configurations="), std::string::npos) << c.canonical();
  EXPECT_NE(c.canonical().find("disk mm_per_px=0 size_mm=0 height_mm=80 density_kg_m3=700 configurations="),
            std::string::npos);
  EXPECT_NE(c.canonical().find("duck mm_per_px=0 size_mm=0 configurations="), std::string::npos)
      << "without them a shape keeps older campaigns' identity";
  EXPECT_EQ(errorOf("shapes:\n  - {builtin: disk, mass_kg: -1}\n", d.string()), "t.yaml:2: key 'mass_kg': must be positive");
  EXPECT_EQ(errorOf("shapes:\n  - {builtin: disk, height_mm: 2000}\n", d.string()),
            "t.yaml:2: key 'height_mm': must be in (0, 1000] mm, got 2000");
  EXPECT_EQ(errorOf("shapes:\n  - {builtin: disk, mass_kg: 1, density_kg_m3: 500}\n", d.string()),
            "t.yaml:2: key 'density_kg_m3': give either mass_kg or density_kg_m3, not both");
  fs::remove_all(d);
}

TEST(CampaignFile, DistributionsAreSeededAndBounded) {
  const std::string text = "shapes: [disk]\nseed: 7\nconditions:\n  mu: {uniform: [0.3, 0.9]}\n"
                           "  weight: {choice: [0.5, 2]}\n  pos_error_mm: {normal: [2, 1], min: 0}\n"
                           "  yaw_error_deg: [0, 5]\n  samples: 50\n";
  const Campaign a = parse(text), b = parse(text);
  ASSERT_EQ(a.conditions.size(), 100u);  // yaw grid of 2 x 50 samples
  std::set<double> weights, mus;
  for (std::size_t i = 0; i < a.conditions.size(); ++i) {
    const auto& c = a.conditions[i];
    EXPECT_EQ(c.mu, b.conditions[i].mu);
    EXPECT_EQ(c.pos_error_mm, b.conditions[i].pos_error_mm);
    EXPECT_GE(c.mu, 0.3);
    EXPECT_LE(c.mu, 0.9);
    EXPECT_GE(c.pos_error_mm, 0);
    EXPECT_DOUBLE_EQ(c.yaw_error_deg, i < 50 ? 0 : 5);
    weights.insert(c.weight);
    mus.insert(c.mu);
  }
  EXPECT_EQ(weights, (std::set<double>{0.5, 2}));
  EXPECT_GT(mus.size(), 90u);
  std::string other = text;
  other.replace(other.find("seed: 7"), 7, "seed: 8");
  EXPECT_NE(parse(other).conditions[0].mu, a.conditions[0].mu);

  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: {uniform: [0.3, 0.9]}\n"),
            "t.yaml:2: key 'samples': required when a condition is a distribution (draws per grid point)");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: {uniform: [0.9, 0.3]}\n  samples: 2\n"),
            "t.yaml:3: key 'uniform': low must not exceed high");
  EXPECT_EQ(errorOf("shapes: [disk]\nconditions:\n  mu: [0.3]\n  samples: 2\n"),
            "t.yaml:4: key 'samples': only meaningful when a condition is a distribution");
}

TEST(CampaignFile, CanonicalTextIgnoresLayoutButNotValues) {
  const Campaign a = parse("shapes: [disk, star]\nseed: 3\nconditions: {mu: [0.3, 0.6]}\n");
  const Campaign b = parse("# a comment\nseed:   3\nshapes:\n  - disk   # first\n  - star\nconditions:\n"
                           "  mu:\n    - 0.30\n    - 0.6\n");
  EXPECT_EQ(a.canonical(), b.canonical());
  EXPECT_NE(a.canonical(), parse("shapes: [disk, star]\nseed: 3\nconditions: {mu: [0.3, 0.7]}\n").canonical());
  EXPECT_NE(a.canonical(), parse("shapes: [disk, star]\nseed: 4\nconditions: {mu: [0.3, 0.6]}\n").canonical());
  EXPECT_NE(a.canonical(), parse("shapes: [star, disk]\nseed: 3\nconditions: {mu: [0.3, 0.6]}\n").canonical());
}

TEST(CampaignFile, EngineIsAPhysicsKeyAndEnginesATopLevelList) {
  using V = std::vector<EngineKind>;
  const Campaign plain = parse("shapes: [disk]\n");
  EXPECT_EQ(plain.engines, V{EngineKind::Bullet});
  EXPECT_EQ(plain.physics.engine, EngineKind::Bullet);
  const Campaign mujoco = parse("shapes: [disk]\nphysics:\n  engine: mujoco\n  hold_s: 0.2\n");
  EXPECT_EQ(mujoco.engines, V{EngineKind::Mujoco});
  EXPECT_EQ(mujoco.physics.engine, EngineKind::Mujoco);
  EXPECT_DOUBLE_EQ(mujoco.physics.hold_s, 0.2);
  // Either order of the list: the same campaign, in enum order.
  const Campaign both = parse("shapes: [disk]\nengines: [mujoco, bullet]\n");
  EXPECT_EQ(both.engines, (V{EngineKind::Bullet, EngineKind::Mujoco}));
  EXPECT_EQ(both.physics.engine, EngineKind::Bullet);
  EXPECT_EQ(both.canonical(), parse("shapes: [disk]\nengines: [bullet, mujoco]\n").canonical());
  EXPECT_NE(both.canonical().find("\nengines bullet mujoco\n"), std::string::npos) << both.canonical();

  // Bullet alone, however spelled, is the campaign it was before engines existed.
  EXPECT_EQ(plain.canonical().find("engine"), std::string::npos) << plain.canonical();
  for (const char* bullet : {"physics: {engine: bullet}\n", "engines: [bullet]\n"})
    EXPECT_EQ(parse(std::string("shapes: [disk]\n") + bullet).canonical(), plain.canonical()) << bullet;
  // A list of one is the physics key.
  EXPECT_EQ(mujoco.canonical(), parse("shapes: [disk]\nengines: [mujoco]\nphysics: {hold_s: 0.2}\n").canonical());
  EXPECT_NE(mujoco.canonical().find("\nengines mujoco\n"), std::string::npos) << mujoco.canonical();
  EXPECT_NE(both.canonical(), plain.canonical());
  EXPECT_NE(both.canonical(), parse("shapes: [disk]\nengines: [mujoco]\n").canonical());
}

TEST(CampaignFile, BadEnginesNameTheKeyAndTheEngines) {
  EXPECT_EQ(errorOf("shapes: [disk]\nphysics:\n  engine: ode\n"),
            "t.yaml:3: key 'engine': expected bullet or mujoco, got 'ode'");
  EXPECT_EQ(errorOf("shapes: [disk]\nphysics: {engine: Bullet}\n"),
            "t.yaml:2: key 'engine': expected bullet or mujoco, got 'Bullet'");
  EXPECT_EQ(errorOf("shapes: [disk]\nphysics: {engine: [bullet]}\n"), "t.yaml:2: key 'engine': expected bullet or mujoco");
  EXPECT_EQ(errorOf("shapes: [disk]\nengines: [bullet, ode]\n"),
            "t.yaml:2: key 'engines': expected bullet or mujoco, got 'ode'");
  EXPECT_EQ(errorOf("shapes: [disk]\nengines:\n  - mujoco\n  - mujoco\n"), "t.yaml:4: key 'engines': mujoco is listed twice");
  for (const char* not_a_list : {"[]", "mujoco", "{bullet: 1}", "~"})
    EXPECT_EQ(errorOf(std::string("shapes: [disk]\nengines: ") + not_a_list + "\n"),
              "t.yaml:2: key 'engines': expected a non-empty list of engines (bullet or mujoco)")
        << not_a_list;
  const char* both = "t.yaml:2: key 'engines': give either 'engines' or 'physics: engine', not both";
  EXPECT_EQ(errorOf("shapes: [disk]\nengines: [bullet, mujoco]\nphysics: {engine: mujoco}\n"), both);
  EXPECT_EQ(errorOf("shapes: [disk]\nengines: [mujoco]\nphysics: {engine: mujoco}\n"), both);
  EXPECT_EQ(errorOf("physics: {engine: bullet}\nengines: [bullet]\nshapes: [disk]\n"), both);
}

TEST(CampaignPlan, EveryTrialOncePerEngineWithTheSameConditionsAndSeed) {
  const std::string text = "shapes: [disk, star]\nseed: 9\nconfigurations: {top: 2, sample: 1}\n"
                           "conditions: {mu: [0.3, 0.8], pos_error_mm: {uniform: [0, 2]}, samples: 2, repeats: 2}\n";
  const auto plan = [](const Campaign& c) {
    std::vector<Ranking> rs;
    for (const auto& s : c.shapes) rs.push_back(campaign::testing::fakeRanking(s.name, 11));
    return buildPlan(c, std::move(rs), false);
  };
  const Plan one = plan(parse(text));
  const Plan two = plan(parse(text + "engines: [mujoco, bullet]\n"));
  const Plan mujoco = plan(parse(text + "physics: {engine: mujoco}\n"));
  ASSERT_EQ(one.trials.size(), 2u * 3 * 4 * 2);
  ASSERT_EQ(two.trials.size(), 2 * one.trials.size());
  ASSERT_EQ(mujoco.trials.size(), one.trials.size());
  for (std::size_t i = 0; i < one.trials.size(); ++i) {
    const PlannedTrial& single = one.trials[i];
    const PlannedTrial& b = two.trials[2 * i];
    const PlannedTrial& m = two.trials[2 * i + 1];
    SCOPED_TRACE(single.key.label());
    EXPECT_EQ(single.key.engine, EngineKind::Bullet);
    EXPECT_EQ(b.key, single.key);
    TrialKey on_mujoco = single.key;
    on_mujoco.engine = EngineKind::Mujoco;
    EXPECT_EQ(m.key, on_mujoco);
    EXPECT_EQ(mujoco.trials[i].key, on_mujoco);
    EXPECT_EQ(m.key.text(), b.key.text());
    EXPECT_EQ(m.key.label(), m.key.text() + "|mujoco");
    for (const PlannedTrial* t : {&b, &m, &mujoco.trials[i]}) {
      EXPECT_EQ(t->conditions.seed, single.conditions.seed);
      EXPECT_EQ(t->conditions.mu, single.conditions.mu);
      EXPECT_EQ(t->conditions.weight, single.conditions.weight);
      EXPECT_EQ(t->conditions.pos_error_mm, single.conditions.pos_error_mm);
      EXPECT_EQ(t->conditions.yaw_error_deg, single.conditions.yaw_error_deg);
      EXPECT_EQ(t->rank, single.rank);
      EXPECT_EQ(t->criteria, single.criteria);
    }
  }
  // A store refuses to mix them: each plan has its own fingerprint.
  EXPECT_NE(planFingerprint(two), planFingerprint(one));
  EXPECT_NE(planFingerprint(mujoco), planFingerprint(one));
}

TEST(CampaignPlan, TrialSeedsDependOnlyOnSeedAndKey) {
  const TrialKey k{"disk", 3, 1, 0};
  EXPECT_EQ(trialSeed(5, k), trialSeed(5, TrialKey{"disk", 3, 1, 0}));
  std::set<std::uint64_t> seeds;
  for (int cfg = 0; cfg < 10; ++cfg)
    for (int cond = 0; cond < 10; ++cond)
      for (int rep = 0; rep < 3; ++rep) {
        const std::uint64_t s = trialSeed(5, TrialKey{"disk", cfg, cond, rep});
        EXPECT_LT(s, 1ULL << 63);
        EXPECT_NE(s, 0u);
        seeds.insert(s);
      }
  EXPECT_EQ(seeds.size(), 300u);
  EXPECT_NE(trialSeed(5, k), trialSeed(6, k));
  EXPECT_EQ(k.text(), "disk|3|1|0");
}

TEST(CampaignPlan, SelectsTopAndOnePerStratum) {
  Ranking r;
  for (int i = 0; i < 23; ++i) r.config_order.push_back(100 + i);  // ids in rank order
  ConfigSelection sel;
  sel.top = 3;
  sel.sample = 4;
  const auto ids = selectConfigurations(r, sel, 11);
  ASSERT_EQ(ids.size(), 7u);
  EXPECT_EQ(ids[0], 100);
  EXPECT_EQ(ids[2], 102);
  // Remaining 20 ranks in 4 strata of 5: one pick in each.
  for (int j = 0; j < 4; ++j) {
    EXPECT_GE(ids[3 + j], 103 + 5 * j);
    EXPECT_LT(ids[3 + j], 108 + 5 * j);
  }
  EXPECT_EQ(ids, selectConfigurations(r, sel, 11));
  bool differs = false;
  for (std::uint64_t s = 12; s < 20 && !differs; ++s) differs = selectConfigurations(r, sel, s) != ids;
  EXPECT_TRUE(differs);
  sel.all = true;
  EXPECT_EQ(selectConfigurations(r, sel, 1), r.config_order);
  sel = {};
  sel.top = 40;
  sel.sample = 5;
  EXPECT_EQ(selectConfigurations(r, sel, 1).size(), 23u);  // never more than there are
}

// Weights on C2 only, lower is better: the learned order is the order of C2.
LearnedWeights c2Weights() {
  LearnedWeights w;
  w.campaign = "learned-on-others";
  w.criteria[C2] = {Transform::Clip, 1e9, 2};
  return w;
}

TEST(CampaignFile, SelectionWeightsRankTheTrialsAndAreInTheDefinition) {
  const fs::path dir = tempDir("weights");
  writeFile(dir / "w.json", io::weightsJson(c2Weights()));
  const std::string base = "name: learned\nshapes: [duck]\nconfigurations: {top: 3, sample: 0}\n";
  const Campaign plain = parse(base, dir.string());
  const Campaign learned = parse(base + "selection: {mu: 0.4, weights: w.json}\n", dir.string());
  EXPECT_FALSE(plain.weights);
  ASSERT_TRUE(learned.weights);
  EXPECT_EQ(learned.weights->campaign, "learned-on-others");
  EXPECT_EQ(plain.ranking(), "quality");
  EXPECT_EQ(learned.ranking().rfind("learned_score weights=w.json campaign=learned-on-others fnv1a64=", 0), 0u)
      << learned.ranking();
  EXPECT_EQ(plain.canonical().find("ranking"), std::string::npos);  // old campaigns keep their identity
  EXPECT_NE(learned.canonical().find("ranking " + learned.ranking() + "\n"), std::string::npos);
  // Other weights in the same file name: another definition.
  LearnedWeights w2 = c2Weights();
  w2.criteria[C2].weight = 3;
  writeFile(dir / "w.json", io::weightsJson(w2));
  EXPECT_NE(parse(base + "selection: {weights: w.json}\n", dir.string()).canonical(), learned.canonical());
  // The top 3 are the three lowest C2, not the three lowest sums.
  const Plan plan = buildPlan(learned, rankCampaignShapes(learned, 1), false);
  const Ranking sum_ranked = rankCampaignShapes(plain, 1).front();
  std::vector<double> c2;
  for (const auto& rc : sum_ranked.configs) c2.push_back(rc.criteria[C2]);
  std::sort(c2.begin(), c2.end());
  std::set<int> ids;
  for (const auto& t : plan.trials) {
    ids.insert(t.key.config_id);
    EXPECT_LE(t.criteria[C2], c2[2] + 1e-12);
    EXPECT_LE(t.rank, 3);
    EXPECT_EQ(t.quality, sum_ranked.configs[static_cast<std::size_t>(t.key.config_id)].quality);  // still the sum
  }
  EXPECT_EQ(ids.size(), 3u);
}

TEST(CampaignFile, ABadWeightsFileIsNamedWithItsKey) {
  const fs::path dir = tempDir("bad_weights");
  std::string text = io::weightsJson(c2Weights());
  text.replace(text.find("\"transform\": \"clip\""), 19, "\"transform\": 3");
  writeFile(dir / "w.json", text);
  const std::string base = "shapes: [duck]\nselection: {weights: ";
  EXPECT_EQ(errorOf(base + "w.json}\n", dir.string()),
            (dir / "w.json").string() + ": key 'criteria.c1.transform': must be \"clip\" or \"log1p_clip\"");
  EXPECT_NE(errorOf(base + "none.json}\n", dir.string()).find("none.json: cannot read the weights file"),
            std::string::npos);
  EXPECT_NE(errorOf(base + "[w.json]}\n", dir.string()).find("key 'weights'"), std::string::npos);
}

TEST(CampaignPlan, ShardsPartitionTheTrials) {
  EXPECT_EQ(parseShard("2/3"), std::make_pair(2, 3));
  EXPECT_THROW(parseShard("0/3"), InputError);
  EXPECT_THROW(parseShard("4/3"), InputError);
  EXPECT_THROW(parseShard("1/3x"), InputError);
  EXPECT_THROW(parseShard("13"), InputError);
  for (std::size_t i = 0; i < 50; ++i) {
    int owners = 0;
    for (int k = 1; k <= 3; ++k) owners += inShard(i, k, 3);
    EXPECT_EQ(owners, 1);
  }
}
