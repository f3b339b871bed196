// Snapshots of trial moments: the object prism, scenes built from moments (poses, overlays,
// exploded bodies), files per moment, failures marked per snapshot, contact sheets.
#include "gripsim/render/snapshot.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <sys/wait.h>

namespace fs = std::filesystem;
using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::render;
using gripsim::io::Image;

namespace {

Contour lShape() { return makeContour({{-40, -30}, {40, -30}, {40, 0}, {0, 0}, {0, 30}, {-40, 30}}, "L"); }

// A hand of two box links (metres, as the URDF meshes are).
HandModel boxHand() {
  HandModel hand;
  auto box = std::make_shared<TriangleMesh>();
  for (int i = 0; i < 8; ++i)
    box->vertices_m.push_back({float(i & 1 ? 0.01 : -0.01), float(i & 2 ? 0.01 : -0.01), float(i & 4 ? 0.03 : -0.03)});
  box->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const char* name : {"palm", "f1_proximal"}) {
    HandModel::Link link;
    link.name = name;
    link.visual = box;
    hand.links.push_back(link);
  }
  return hand;
}

Mat4d translation(double x, double y, double z) {
  Mat4d m = identityMat4();
  m[12] = x, m[13] = y, m[14] = z;
  return m;
}

TrialMoment moment(const std::string& name) {
  TrialMoment m;
  m.name = name;
  m.bodies = {{"table", identityMat4()}, {"object", translation(10, 0, 0)},
              {"palm", translation(0, 0, 120)}, {"f1_proximal", translation(-55, 0, 30)}};
  m.contacts.push_back({-40, 0, 25, 5, 0, 0});
  return m;
}

}  // namespace

TEST(Snapshot, PrismIsClosedAndSpansTheContour) {
  const auto prism = makePrismMesh(lShape(), 50);
  EXPECT_FLOAT_EQ(prism->min_mm[0], -40.f);
  EXPECT_FLOAT_EQ(prism->max_mm[1], 30.f);
  EXPECT_FLOAT_EQ(prism->max_mm[2], 50.f);
  // Closed surface: the signed volume (divergence theorem) is the area times the height,
  // which also checks that every face is oriented outward.
  double volume = 0;
  for (std::size_t i = 0; i < prism->positions_mm.size(); i += 3) {
    const auto& a = prism->positions_mm[i];
    const auto& b = prism->positions_mm[i + 1];
    const auto& c = prism->positions_mm[i + 2];
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  EXPECT_NEAR(volume, 3600.0 * 50.0, 1.0);
}

TEST(Snapshot, SceneOfAMomentPlacesBodiesAndOverlays) {
  const SnapshotModels models = makeSnapshotModels(boxHand(), lShape(), 50);
  ASSERT_EQ(models.links.size(), 2u);
  Configuration planned;
  planned.contacts_mm = {Vec2(-40, 0), Vec2(40, -15), Vec2(0, 30)};
  SnapshotOptions opts;
  RenderScene plain = sceneOfMoment(models, moment("closed"), &planned, opts);
  EXPECT_EQ(plain.items.size(), 3u);  // object and two links; the table is the renderer's
  EXPECT_TRUE(plain.markers.empty());
  Vec3d lo, hi;
  plain.bounds(&lo, &hi);
  EXPECT_NEAR(lo[0], -65, 1e-3);   // the link box (10 mm half width, mm from m) at x = -55
  EXPECT_NEAR(hi[2], 150, 1e-3);   // the palm box reaches 120 + 30
  opts.overlay_contacts = opts.overlay_planned = true;
  const RenderScene over = sceneOfMoment(models, moment("closed"), &planned, opts);
  ASSERT_EQ(over.markers.size(), 3u + 2u);  // three planned points, a contact and its arrow
  // Planned contacts follow the object's pose (shifted by x + 10) at mid-height.
  EXPECT_NEAR(over.markers[0].from_mm[0], -30, 1e-9);
  EXPECT_NEAR(over.markers[0].from_mm[2], 25, 1e-9);
  // The force arrow ends at the contact and points along the force on the object (+x).
  const Marker& arrow = over.markers.back();
  ASSERT_EQ(arrow.kind, Marker::Kind::Arrow);
  EXPECT_NEAR(arrow.to_mm[0], -40, 1e-9);
  EXPECT_LT(arrow.from_mm[0], -40);

  // An exploded body (non-finite pose) is left out rather than breaking the picture.
  TrialMoment bad = moment("end");
  bad.bodies[2].world_from_body_mm[12] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sceneOfMoment(models, bad, nullptr, SnapshotOptions{}).items.size(), 2u);
}

TEST(Snapshot, WritesOnePngPerKeptMomentAndMarksFailures) {
  ::unsetenv("DISPLAY");
  const fs::path dir = gripsim::testing::processTempDir() / "snapshot";
  fs::create_directories(dir);
  const SnapshotModels models = makeSnapshotModels(boxHand(), lShape(), 50);
  SnapshotOptions opts;
  opts.width = 160;
  opts.height = 120;
  opts.moments = {"closed", "end"};
  TrialSnapshotter snap(models, opts);
  const MomentObserver observe = snap.observer();
  for (const auto& name : trialMomentNames()) observe(moment(name));
  ASSERT_EQ(snap.moments().size(), 2u);
  const auto shots = snap.render(dir.string(), "l_");
  ASSERT_EQ(shots.size(), 2u);
  for (const auto& s : shots) {
    EXPECT_TRUE(s.ok) << s.failure;
    const Image back = io::readImage(s.path);
    EXPECT_EQ(back.width, 160);
    EXPECT_EQ(back.height, 120);
  }
  EXPECT_EQ(shots[0].path, (dir / "l_closed.png").string());
  EXPECT_TRUE(fs::exists(dir / "l_end.png"));
  EXPECT_FALSE(fs::exists(dir / "l_lifted.png"));
  EXPECT_DOUBLE_EQ(shots[1].object_z_mm, 0);  // the object rests on the table

  // The object's height at a moment: what the captions of a lifted or a dropped grip say.
  TrialSnapshotter lifted(models, opts);
  TrialMoment up = moment("end");
  up.bodies[1].world_from_body_mm = translation(10, 0, 97);
  lifted.observer()(up);
  const auto high = lifted.render();
  ASSERT_EQ(high.size(), 1u);
  EXPECT_DOUBLE_EQ(high[0].object_z_mm, 97);

  // A size the renderer refuses: each snapshot is marked with the reason, nothing written.
  opts.width = 0;
  TrialSnapshotter broken(models, opts);
  broken.observer()(moment("closed"));
  const auto failed = broken.render(dir.string(), "broken_");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_FALSE(failed[0].ok);
  EXPECT_NE(failed[0].failure.find("size"), std::string::npos) << failed[0].failure;
  EXPECT_FALSE(fs::exists(dir / "broken_closed.png"));
  fs::remove_all(dir);
}

TEST(Snapshot, ContactSheetLaysOutCellsInAGrid) {
  Image pic;
  pic.width = 64;
  pic.height = 48;
  pic.rgb.assign(64 * 48 * 3, 200);
  std::vector<SheetCell> cells(4);
  for (int i = 0; i < 4; ++i) cells[i] = {i == 2 ? Image{} : pic, "rank " + std::to_string(i + 1), "success", i != 1};
  const Image sheet = composeContactSheet(cells, "L: top 4", 3, 160);
  // Three columns of 160 + padding; two rows of 120-pixel pictures with captions, a heading.
  EXPECT_EQ(sheet.width, 8 + 3 * (160 + 8));
  EXPECT_EQ(sheet.height, 40 + 2 * (120 + 44 + 8) + 8);
  EXPECT_EQ(sheet.rgb.size(), std::size_t(sheet.width) * sheet.height * 3);
  // The first picture is copied (grey 200) into its cell.
  const std::size_t inside = (std::size_t(40 + 60) * sheet.width + 8 + 80) * 3;
  EXPECT_EQ(sheet.rgb[inside], 200);
}

// The command end to end: a real trial of a built-in shape, one PNG per asked moment, no
// DISPLAY; bad input is one line and exit code 2.
TEST(SnapshotCommand, WritesTheAskedMomentsAndRejectsBadInput) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim is not built in this configuration";
  const fs::path dir = gripsim::testing::processTempDir() / "snapcmd";
  const std::string run = "env -u DISPLAY " + exe + " snapshot square --config best --moments closed,end"
                          " --size 160x120 --overlay-contacts --out " + dir.string() + " > " +
                          (dir.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0) << run;
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++pngs;
    EXPECT_EQ(entry.path().extension(), ".png") << entry.path();
    const Image im = io::readImage(entry.path().string());
    EXPECT_EQ(im.width, 160);
    EXPECT_EQ(im.height, 120);
  }
  EXPECT_EQ(pngs, 2);
  const std::string bad = exe + " snapshot square --size 0x0 --out " + dir.string() + " 2> " + dir.string() + ".err";
  const int rc = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
  fs::remove_all(dir);
  fs::remove(dir.string() + ".log");
  fs::remove(dir.string() + ".err");
}

// A stored trial rendered again: snapshot runs the trial simulate runs for the same
// configuration, conditions (palm errors included), seed, engine and physics keys, so its
// outcome is simulate's (tools/engine_snapshots.py relies on it).
TEST(SnapshotCommand, RunsTheTrialSimulateRunsForTheSameConditionsAndSettings) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim is not built in this configuration";
  const fs::path dir = gripsim::testing::processTempDir() / "snapcond";
  fs::remove_all(dir);
  const auto trialWith = [](const char* pos_error_mm) {
    return std::string(" duck --config 3 --mu 0.2 --weight 2 --pos-error-mm ") + pos_error_mm +
           " --yaw-error-deg 4 --seed 7 --engine bullet --physics hold_s=0.2 --physics base_mass_kg=0.25";
  };
  const std::string trial = trialWith("2");
  const std::string log = dir.string() + ".log", json = dir.string() + ".json";
  const std::string snap = "env -u DISPLAY " + exe + " snapshot" + trial + " --moments end --size 64x48 --samples 1 --out " +
                           dir.string() + " > " + log + " 2>&1";
  ASSERT_EQ(std::system(snap.c_str()), 0) << snap;
  EXPECT_TRUE(fs::is_regular_file(dir / "duck_config3_end.png"));
  const std::string sim = exe + " simulate" + trial + " --no-disturbance --json > " + json;
  ASSERT_EQ(std::system(sim.c_str()), 0) << sim;
  const auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  // "duck config 3 (rank R): OUTCOME[: reason]" against the JSON's outcome and reason.
  const std::string printed = slurp(log), j = slurp(json);
  const auto field = [&](const std::string& key) {
    const auto at = j.find("\"" + key + "\":\"");
    return at == std::string::npos ? std::string("?") : j.substr(at + key.size() + 4, j.find('"', at + key.size() + 4) - at - key.size() - 4);
  };
  const std::string outcome = field("outcome"), reason = field("failure_reason");
  EXPECT_NE(printed.find("): " + outcome + (reason.empty() ? "\n" : ": " + reason + "\n")), std::string::npos)
      << printed << "\n" << j;
  // And a different palm error gives a different trial.
  const std::string other = exe + " simulate" + trialWith("0") + " --no-disturbance --json > " + json + "0";
  ASSERT_EQ(std::system(other.c_str()), 0);
  EXPECT_NE(slurp(json + "0").substr(slurp(json + "0").find("\"applied_palm_offset_mm\"")),
            j.substr(j.find("\"applied_palm_offset_mm\"")));
  fs::remove_all(dir);
  for (const auto& f : {log, json, json + "0"}) fs::remove(f);
}
