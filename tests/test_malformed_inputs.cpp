// Malformed inputs: well over a thousand generated bad contour files, images and
// campaign files through the loaders (and the ranking, when a loader accepts one), and a few
// hundred of them through the real gripsim executable. The contract: never a crash, never a
// hang, every rejection one line; through the executable, "gripsim: error: ..." and exit 2.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "process_util.hpp"
#include "temp_dir.hpp"

using namespace gripsim;
namespace fs = std::filesystem;

namespace {

// ---- Seeded generator, independent of the standard library's distributions ----
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (next() >> 11) * (1.0 / 9007199254740992.0); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  template <class T> const T& pick(const std::vector<T>& v) { return v[next() % v.size()]; }
};

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string polygonText(const std::vector<std::pair<double, double>>& pts, bool commas = false) {
  std::string t;
  for (const auto& [x, y] : pts) t += num(x) + (commas ? "," : " ") + num(y) + "\n";
  return t;
}

// A random star-shaped simple polygon around (cx, cy).
std::vector<std::pair<double, double>> randomStar(Rng& rng, int n, double r = 40) {
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + rng.uniform(0.1, 0.9)) / n;
    const double rr = r * rng.uniform(0.5, 1.0);
    pts.emplace_back(rr * std::cos(a), rr * std::sin(a));
  }
  return pts;
}

// ---- Watchdog: an input that takes longer than this is a hang; report it and abort ----
class Watchdog {
public:
  explicit Watchdog(double limit_s) : limit_s_(limit_s), thread_([this] { loop(); }) {}
  ~Watchdog() {
    done_ = true;
    thread_.join();
  }
  void start(const std::string& label) {
    std::lock_guard<std::mutex> g(m_);
    label_ = label;
    t0_ = std::chrono::steady_clock::now();
    busy_ = true;
  }
  void stop() { busy_ = false; }

private:
  void loop() {
    while (!done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::lock_guard<std::mutex> g(m_);
      if (busy_ && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() > limit_s_) {
        std::cerr << "HANG: input '" << label_ << "' took over " << limit_s_ << " s\n";
        std::abort();
      }
    }
  }
  double limit_s_;
  std::atomic<bool> done_{false}, busy_{false};
  std::mutex m_;
  std::string label_;
  std::chrono::steady_clock::time_point t0_;
  std::thread thread_;
};

// What became of the inputs of one family.
struct Tally {
  long tried = 0, rejected = 0, accepted = 0;
};
Tally g_total;
std::mutex g_total_m;
void addToTotal(const Tally& t) {
  std::lock_guard<std::mutex> g(g_total_m);
  g_total.tried += t.tried;
  g_total.rejected += t.rejected;
  g_total.accepted += t.accepted;
}

enum class Expect { Reject, Either };

// Runs one in-process input: `load` either returns normally (accepted; then `after` may run
// more of the pipeline on it) or throws InputError with a one-line message. Anything else
// fails the test with the input's label.
void tryInput(Watchdog& dog, Tally& tally, const std::string& label, Expect expect, const std::function<void()>& load) {
  ++tally.tried;
  dog.start(label);
  try {
    load();
    ++tally.accepted;
    EXPECT_EQ(expect, Expect::Either) << label << ": accepted, should have been rejected";
  } catch (const InputError& e) {
    ++tally.rejected;
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << label << ": message spans lines: " << what;
    if (label.back() != ' ') EXPECT_FALSE(e.source().empty()) << label;  // an empty path names nothing
    EXPECT_FALSE(e.problem().empty()) << label;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": not an InputError: " << e.what();
  } catch (...) {
    ADD_FAILURE() << label << ": threw a non-exception";
  }
  dog.stop();
}

// The pipeline after loading: an accepted contour must rank without anything but InputError.
void rankIt(const Contour& c) { (void)rankContour(c); }

fs::path scratch(const std::string& name) {
  const fs::path d = gripsim::testing::processTempDir() / ("malformed_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string randomBytes(Rng& rng, size_t n) {
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng.next() & 0xff);
  return s;
}

// A valid silhouette (a dark ellipse on white) encoded in the given format.
std::string validImage(Rng& rng, const std::string& ext) {
  cv::Mat img(rng.integer(20, 120), rng.integer(20, 120), CV_8UC1, cv::Scalar(255));
  cv::ellipse(img, cv::Point(img.cols / 2, img.rows / 2), cv::Size(img.cols / 3, img.rows / 4), rng.uniform(0, 180), 0,
              360, cv::Scalar(0), cv::FILLED);
  std::vector<unsigned char> buf;
  cv::imencode(ext, img, buf);
  return std::string(buf.begin(), buf.end());
}

// ---- Contour-text families ----
const std::vector<std::string> kNonFinite = {"nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e400", "-1e999",
                                             "1e309", "0x1p2000", "nan(0x1)"};
const std::vector<std::string> kNotNumbers = {"x", "1.2.3", "--1", "1e", "e5", "0x10", "1_000", "١٢", "1,5e", "+-2",
                                              "\"3\"", "three", "1..", ".", "-", "+", "1e+", "12abc"};

std::vector<std::pair<std::string, std::string>> contourFamilies(Rng& rng, std::vector<Expect>& expects) {
  std::vector<std::pair<std::string, std::string>> out;  // (label, text)
  auto add = [&](const std::string& label, const std::string& text, Expect e) {
    out.emplace_back(label, text);
    expects.push_back(e);
  };
  const std::vector<std::pair<double, double>> square = {{0, 0}, {60, 0}, {60, 40}, {0, 40}};
  for (int i = 0; i < 110; ++i) {  // a non-finite coordinate somewhere
    auto pts = randomStar(rng, rng.integer(4, 12));
    std::string t;
    const size_t bad = rng.next() % pts.size();
    const bool bad_x = rng.next() & 1;
    for (size_t k = 0; k < pts.size(); ++k) {
      const std::string x = (k == bad && bad_x) ? rng.pick(kNonFinite) : num(pts[k].first);
      const std::string y = (k == bad && !bad_x) ? rng.pick(kNonFinite) : num(pts[k].second);
      t += x + " " + y + "\n";
    }
    add("nonfinite#" + std::to_string(i), t, Expect::Reject);
  }
  for (int i = 0; i < 90; ++i) {  // huge coordinates: over 1 km, up to 1e300
    auto pts = randomStar(rng, rng.integer(3, 10));
    const double scale = std::pow(10.0, rng.uniform(6.5, 300));
    if (rng.next() & 1) {
      for (auto& p : pts) p.first *= scale, p.second *= scale;
    } else {
      pts[rng.next() % pts.size()].first = (rng.next() & 1 ? 1 : -1) * scale;
    }
    add("huge#" + std::to_string(i), polygonText(pts), Expect::Reject);
  }
  for (int i = 0; i < 60; ++i) {  // not numbers
    auto pts = randomStar(rng, 5);
    std::string t = polygonText(pts);
    t += (rng.next() & 1 ? rng.pick(kNotNumbers) + " 1\n" : "2 " + rng.pick(kNotNumbers) + "\n");
    add("notnumber#" + std::to_string(i), t, Expect::Reject);
  }
  for (int i = 0; i < 80; ++i) {  // duplicated vertices: all equal, or some repeated in place
    auto pts = randomStar(rng, rng.integer(3, 10));
    if (i % 4 == 0) {
      for (auto& p : pts) p = pts[0];
      add("alldup#" + std::to_string(i), polygonText(pts), Expect::Reject);
    } else {
      std::vector<std::pair<double, double>> d;
      for (const auto& p : pts)
        for (int r = rng.integer(1, 3); r > 0; --r) d.push_back(p);
      add("dup#" + std::to_string(i), polygonText(d), Expect::Either);
    }
  }
  for (int i = 0; i < 80; ++i) {  // collinear: every vertex on one line
    const double a = rng.uniform(0, M_PI), ox = rng.uniform(-100, 100), oy = rng.uniform(-100, 100);
    std::vector<std::pair<double, double>> pts;
    for (int k = rng.integer(3, 20); k > 0; --k) {
      const double t = rng.uniform(-50, 50);
      pts.emplace_back(ox + t * std::cos(a), oy + t * std::sin(a));
    }
    // exactly representable lines too (axis-aligned), where rounding cannot add area
    if (i % 3 == 0)
      for (auto& p : pts) p.second = oy;
    add("collinear#" + std::to_string(i), polygonText(pts), i % 3 == 0 ? Expect::Reject : Expect::Either);
  }
  for (int i = 0; i < 100; ++i) {  // bow-ties and figure-eights
    const double w = rng.uniform(1, 100), h = rng.uniform(1, 100), dx = rng.uniform(-50, 50), dy = rng.uniform(-50, 50);
    if (i % 2 == 0) {
      add("bowtie#" + std::to_string(i), polygonText({{dx, dy}, {dx + w, dy + h}, {dx + w, dy}, {dx, dy + h}}),
          Expect::Reject);
    } else {  // a star with two vertices swapped: usually self-intersecting, sometimes still simple
      auto pts = randomStar(rng, rng.integer(5, 14));
      std::swap(pts[0], pts[pts.size() / 2]);
      add("swapped#" + std::to_string(i), polygonText(pts, i % 4 == 1), Expect::Either);
    }
  }
  for (int i = 0; i < 60; ++i) {  // one- and two-point outlines, and a two-point "closed" one
    std::vector<std::pair<double, double>> pts = {{rng.uniform(-9, 9), rng.uniform(-9, 9)}};
    if (i % 3 != 0) pts.emplace_back(rng.uniform(-9, 9), rng.uniform(-9, 9));
    if (i % 3 == 2) pts.push_back(pts[0]);
    add("fewpoints#" + std::to_string(i), polygonText(pts), Expect::Reject);
  }
  for (int i = 0; i < 40; ++i) {  // wrong field counts and empty fields
    static const std::vector<std::string> lines = {"1 2 3", "1", "1,,2", ",1", "1,", "1, 2, 3", "1;2", "1\t2\t3",
                                                   " , ", "1 2,3"};
    add("fields#" + std::to_string(i), polygonText(square) + lines[i % lines.size()] + "\n", Expect::Reject);
  }
  for (int i = 0; i < 30; ++i) {  // empty, blank and comment-only files
    static const std::vector<std::string> texts = {"", "\n", "   \n\t\n", "# nothing\n", "#\n#\n", "\xEF\xBB\xBF",
                                                   "\r\n\r\n", "# 0 0\n# 1 0\n# 0 1\n"};
    add("empty#" + std::to_string(i), texts[i % texts.size()], Expect::Reject);
  }
  for (int i = 0; i < 120; ++i) {  // random bytes, random printable junk
    std::string t;
    if (i % 2 == 0) {
      t = randomBytes(rng, rng.integer(1, 300));
    } else {
      for (int k = rng.integer(1, 200); k > 0; --k) t += static_cast<char>(rng.integer(32, 126));
    }
    add("junk#" + std::to_string(i), t, Expect::Either);
  }
  for (int i = 0; i < 100; ++i) {  // a valid file cut at a random byte
    const std::string t = polygonText(randomStar(rng, rng.integer(3, 30)), i % 2);
    add("truncated#" + std::to_string(i), t.substr(0, rng.next() % t.size()), Expect::Either);
  }
  for (int i = 0; i < 20; ++i)  // an endless line, and too many vertices
    add("long#" + std::to_string(i), i % 2 ? std::string(5000 + i, '1') : std::string(60000, '\n') + "1 2 3\n",
        Expect::Reject);
  for (int i = 0; i < 4; ++i) {
    std::string t;
    for (int k = 0; k < 50001; ++k) t += std::to_string(k) + " " + std::to_string(k % 7) + "\n";
    add("toomany#" + std::to_string(i), t, Expect::Reject);
  }
  return out;
}

}  // namespace

TEST(MalformedInputs, ContourTextThroughTheReaderAndTheRanking) {
  Watchdog dog(60);
  Rng rng(8001);
  std::vector<Expect> expects;
  const auto inputs = contourFamilies(rng, expects);
  Tally t;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const auto& [label, text] = inputs[i];
    tryInput(dog, t, label, expects[i], [&] { rankIt(io::parseContourText(text, label + ".txt")); });
  }
  // The same bytes as files (a sample), and the dispatch by extension.
  const fs::path dir = scratch("contours");
  for (size_t i = 0; i < inputs.size(); i += 5) {
    const fs::path p = dir / ("in" + std::to_string(i) + (i % 2 ? ".csv" : ".contour"));
    writeBytes(p, inputs[i].second);
    tryInput(dog, t, inputs[i].first + " (file)", expects[i],
             [&] { (void)io::loadShape(p.string(), {}, nullptr); });
  }
  std::cout << "contour inputs: " << t.tried << " tried, " << t.rejected << " rejected, " << t.accepted
            << " accepted and ranked\n";
  addToTotal(t);
  fs::remove_all(dir);
}

TEST(MalformedInputs, FilesThatAreNotFiles) {
  Watchdog dog(30);
  Tally t;
  const fs::path dir = scratch("notfiles");
  fs::create_directories(dir / "adir.txt");
  fs::create_directories(dir / "adir.png");
  fs::create_directories(dir / "adir.yaml");
  writeBytes(dir / "noext", "0 0\n1 0\n0 1\n");
  writeBytes(dir / "unknown.xyz", "0 0\n1 0\n0 1\n");
  const std::vector<std::string> paths = {(dir / "adir.txt").string(), (dir / "adir.png").string(),
                                          (dir / "missing.txt").string(), (dir / "missing.png").string(),
                                          (dir / "noext").string(), (dir / "unknown.xyz").string(),
                                          "/dev/null", "/dev/zero", "", dir.string(), (dir / "adir.yaml").string()};
  io::ImageScale s;
  s.size_mm = 50;
  for (const auto& p : paths) {
    // readContourFile reads any regular file as a contour (only loadShape goes by extension).
    const bool contour_ok = p == (dir / "noext").string() || p == (dir / "unknown.xyz").string();
    tryInput(dog, t, "shape " + p, Expect::Reject, [&] { (void)io::loadShape(p, s, nullptr); });
    tryInput(dog, t, "contour " + p, contour_ok ? Expect::Either : Expect::Reject, [&] { (void)io::readContourFile(p); });
    tryInput(dog, t, "image " + p, Expect::Reject, [&] { (void)io::readSilhouetteImage(p, s, nullptr); });
    tryInput(dog, t, "campaign " + p, Expect::Reject, [&] { (void)campaign::loadCampaignFile(p); });
  }
  std::cout << "non-file inputs: " << t.tried << " tried, " << t.rejected << " rejected\n";
  addToTotal(t);
  fs::remove_all(dir);
}

// Regression: loadCampaignFile("/dev/zero") used to read for ever, so
// `gripsim campaign /dev/zero` hung; campaign files must now be regular files.
TEST(MalformedInputs, CampaignFileFromAnEndlessDevice) {
  Watchdog dog(30);
  Tally t;
  tryInput(dog, t, "campaign /dev/zero", Expect::Reject, [&] { (void)campaign::loadCampaignFile("/dev/zero"); });
}

TEST(MalformedInputs, TruncatedCorruptAndRandomImages) {
  Watchdog dog(60);
  Rng rng(8002);
  Tally t;
  const fs::path dir = scratch("images");
  io::ImageScale scale;
  scale.size_mm = 80;
  int n = 0;
  auto tryFile = [&](const std::string& label, const std::string& ext, const std::string& bytes, Expect e,
                     const io::ImageScale& s) {
    const fs::path p = dir / ("img" + std::to_string(n++) + ext);
    writeBytes(p, bytes);
    io::LoadNotes notes;
    tryInput(dog, t, label, e, [&] { rankIt(io::readSilhouetteImage(p.string(), s, &notes)); });
    fs::remove(p);
  };
  const std::vector<std::string> exts = {".png", ".jpg", ".bmp"};
  for (int i = 0; i < 120; ++i) {  // truncated: every format, cut anywhere before the end
    const std::string ext = exts[i % 3];
    const std::string full = validImage(rng, ext);
    const size_t cut = rng.next() % (full.size() - 1);
    // PNG and JPEG have an end marker; a cut BMP may still decode its header: either.
    tryFile("truncated" + ext + "#" + std::to_string(i), ext, full.substr(0, cut),
            ext == ".bmp" ? Expect::Either : Expect::Reject, scale);
  }
  for (int i = 0; i < 120; ++i) {  // a few bytes flipped anywhere
    const std::string ext = exts[i % 3];
    std::string bytes = validImage(rng, ext);
    for (int k = rng.integer(1, 8); k > 0; --k) bytes[rng.next() % bytes.size()] ^= static_cast<char>(rng.integer(1, 255));
    tryFile("corrupt" + ext + "#" + std::to_string(i), ext, bytes, Expect::Either, scale);
  }
  for (int i = 0; i < 90; ++i) {  // random bytes, with or without a valid signature first
    static const std::vector<std::string> magic = {"", "\x89PNG\r\n\x1a\n", "\xff\xd8\xff", "BM"};
    const std::string ext = exts[i % 3];
    tryFile("random" + ext + "#" + std::to_string(i), ext, magic[i % 4] + randomBytes(rng, rng.integer(0, 2000)),
            Expect::Reject, scale);
  }
  for (int i = 0; i < 60; ++i) {  // decodable images without a usable object
    cv::Mat img;
    switch (i % 6) {
      case 0: img = cv::Mat(rng.integer(1, 40), rng.integer(1, 40), CV_8UC1, cv::Scalar(0)); break;
      case 1: img = cv::Mat(rng.integer(1, 40), rng.integer(1, 40), CV_8UC1, cv::Scalar(255)); break;
      case 2: img = cv::Mat(rng.integer(1, 3), rng.integer(1, 3), CV_8UC1, cv::Scalar(rng.integer(0, 255))); break;
      case 3:  // noise
        img = cv::Mat(rng.integer(4, 60), rng.integer(4, 60), CV_8UC1);
        for (int k = 0; k < img.rows * img.cols; ++k) img.data[k] = static_cast<unsigned char>(rng.next() & 0xff);
        break;
      case 4:  // one-pixel lines only
        img = cv::Mat(50, 50, CV_8UC1, cv::Scalar(255));
        cv::line(img, cv::Point(rng.integer(0, 49), 0), cv::Point(rng.integer(0, 49), 49), cv::Scalar(0), 1);
        break;
      default:  // a 1 x N strip
        img = cv::Mat(1, rng.integer(1, 500), CV_8UC1, cv::Scalar(0));
    }
    std::vector<unsigned char> buf;
    cv::imencode(".png", img, buf);
    tryFile("degenerate#" + std::to_string(i), ".png", std::string(buf.begin(), buf.end()),
            i % 6 == 3 ? Expect::Either : Expect::Reject, scale);
  }
  const std::string good = validImage(rng, ".png");
  const double bad_values[] = {0, -1, NAN, INFINITY, -INFINITY, 1e300, -0.0};
  for (double v : bad_values) {  // bad scales
    io::ImageScale a, b, both;
    a.mm_per_px = v;
    b.size_mm = v;
    both.mm_per_px = both.size_mm = 1;
    const Expect huge = v == 1e300 ? Expect::Either : Expect::Reject;
    tryFile("mm_per_px " + num(v), ".png", good, huge, a);
    tryFile("size_mm " + num(v), ".png", good, huge, b);
    tryFile("both scales", ".png", good, Expect::Reject, both);
    tryFile("no scale", ".png", good, Expect::Reject, io::ImageScale{});
  }
  std::cout << "image inputs: " << t.tried << " tried, " << t.rejected << " rejected, " << t.accepted
            << " accepted and ranked\n";
  addToTotal(t);
  fs::remove_all(dir);
}

namespace {
const char* kCampaign = R"(name: probe
seed: 3
shapes: [disk, square]
configurations: {top: 2, sample: 1}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}
conditions:
  mu: [0.3, 0.8]
  weight: 1
  pos_error_mm: 1
  repeats: 1
physics:
  hold_s: 0.3
)";
// Values of the wrong type (or out of range) for every key that takes a number.
const std::vector<std::string> kWrongValues = {"abc", "[1, 2, x]", "{a: 1}", "-1", ".nan", ".inf", "-.inf", "1e400",
                                               "~", "[]", "{}", "\"\"", "99999999999999999999999", "[[1]]", "!!binary AAAA",
                                               "*nope", "&a", "0x", "yes"};
}  // namespace

TEST(MalformedInputs, CampaignFilesWithWrongTypesAndBrokenYaml) {
  Watchdog dog(60);
  Rng rng(8003);
  Tally t;
  auto parse = [&](const std::string& label, const std::string& text, Expect e) {
    tryInput(dog, t, label, e, [&] { (void)campaign::parseCampaign(text, "bad.yaml", "."); });
  };
  parse("the valid base", kCampaign, Expect::Either);
  EXPECT_EQ(t.accepted, 1) << "the base campaign must be valid for the mutations to mean anything";
  // Every scalar value of the base replaced by every wrong value.
  const std::vector<std::pair<std::string, std::string>> slots = {
      {"seed: 3", "seed: "},          {"top: 2", "top: "},         {"sample: 1", "sample: "},
      {"mu: 0.4", "mu: "},            {"pos_error_mm: 2", "pos_error_mm: "}, {"weight: 1}", "weight: "},
      {"weight: 1\n", "weight: "},    {"pos_error_mm: 1\n", "pos_error_mm: "}, {"repeats: 1", "repeats: "},
      {"hold_s: 0.3", "hold_s: "},    {"mu: [0.3, 0.8]", "mu: "},  {"name: probe", "name: "},
      {"shapes: [disk, square]", "shapes: "}};
  for (const auto& [from, prefix] : slots)
    for (const auto& v : kWrongValues) {
      std::string text = kCampaign;
      const size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      const bool brace = from.back() == '}', nl = from.back() == '\n';
      text.replace(at, from.size(), prefix + v + (brace ? "}" : nl ? "\n" : ""));
      // A few values are legitimately fine for some keys (a name "yes", a shape list "[]" is
      // still wrong ...): the oracle is "accepted or one located line", never anything else.
      parse("campaign " + prefix + v, text, Expect::Either);
    }
  // Unknown, repeated and misplaced keys; wrong top-level types.
  const std::vector<std::string> broken = {
      "", "~", "[]", "42", "\"just a string\"", "- a\n- b\n", "shapes: [disk]\nshapes: [square]\n",
      "shapes: [disk]\nfrobnicate: 1\n", "shapes: [disk]\nphysics: {warp_drive: 9}\n",
      "shapes: [disk]\nconditions: {mu: {uniform: [2, 1]}}\n", "shapes: [disk]\nconditions: {mu: {normal: [1]}}\n",
      "shapes: [disk]\nconditions: {mu: {choice: []}}\n", "shapes: [no_such_shape]\n",
      "shapes: [{file: missing.txt}]\n", "shapes: [{builtin: nope}]\n", "shapes: [{file: x.png, mm_per_px: -1}]\n",
      "shapes: [disk]\nconfigurations: sometimes\n", "shapes: [disk]\nphysics: {hand_urdf: /nonexistent.urdf}\n",
      "shapes: [disk]\nphysics: {time_step_s: 0}\n", "shapes: [disk]\nphysics: {solver_iterations: 0.5}\n",
      "shapes: [disk]\nconditions: {samples: -3}\n", "shapes: [disk]\nconditions: {repeats: 0}\n",
      "shapes: [disk]\n\tseed: 1\n", "shapes: [disk\n", "shapes: {disk\n", "shapes: [disk]\nseed: 'unterminated\n",
      "shapes:\n  - disk\n - square\n", "%YAML 9.9\n---\nshapes: [disk]\n", "shapes: [disk]\n---\nshapes: [square]\n",
      "shapes: &a [disk, *a]\n", "shapes: [disk]\nconditions: {mu: [0.3, .nan]}\n",
      "shapes: [disk]\nconditions: {weight: [0, 1]}\n", "shapes: [disk]\nconditions: {yaw_error_deg: -5}\n",
      "shapes: [disk]\nphysics: {engine: ode}\n", "shapes: [disk]\nphysics: {engine: [bullet]}\n",
      "shapes: [disk]\nengines: [bullet, ode]\n", "shapes: [disk]\nengines: []\n", "shapes: [disk]\nengines: mujoco\n",
      "shapes: [disk]\nengines: [bullet, bullet]\n", "shapes: [disk]\nengines: [mujoco]\nphysics: {engine: mujoco}\n",
      "shapes: [disk]\nengines: [[bullet]]\n", "shapes: [disk]\nengines: {bullet: mujoco}\n"};
  for (size_t i = 0; i < broken.size(); ++i) parse("broken#" + std::to_string(i), broken[i], i == 0 ? Expect::Reject : Expect::Either);
  // Definitely wrong: these must all be refused.
  for (const char* must : {"shapes: [disk]\nseed: abc\n", "shapes: [disk]\nconditions: {mu: .nan}\n",
                           "shapes: [disk]\nconditions: {mu: lots}\n", "shapes: [disk]\nfrobnicate: 1\n",
                           "shapes: [disk]\nshapes: [square]\n", "shapes: [disk]\nphysics: {hold_s: [1]}\n",
                           "shapes: [disk\n", "seed: 1\n", "shapes: [disk]\nphysics: {engine: ode}\n",
                           "shapes: [disk]\nengines: [bullet, ode]\n", "shapes: [disk]\nengines: []\n",
                           "shapes: [disk]\nengines: [bullet]\nphysics: {engine: bullet}\n"})
    parse(std::string("must-reject ") + must, must, Expect::Reject);
  // Truncations and random byte edits of the valid file.
  const std::string base = kCampaign;
  for (int i = 0; i < 150; ++i) parse("cut#" + std::to_string(i), base.substr(0, rng.next() % base.size()), Expect::Either);
  for (int i = 0; i < 150; ++i) {
    std::string s = base;
    for (int k = rng.integer(1, 6); k > 0; --k) s[rng.next() % s.size()] = static_cast<char>(rng.integer(1, 255));
    parse("edit#" + std::to_string(i), s, Expect::Either);
  }
  for (int i = 0; i < 60; ++i) parse("bytes#" + std::to_string(i), randomBytes(rng, rng.integer(1, 400)), Expect::Either);
  std::cout << "campaign inputs: " << t.tried << " tried, " << t.rejected << " rejected, " << t.accepted
            << " accepted\n";
  addToTotal(t);
}

// A valid weights.json (what gripsim report writes) and its broken variants.
std::string validWeights() {
  LearnedWeights w;
  w.campaign = "probe";
  w.clip_level = 0.9;
  w.intercept = 1.5;
  for (int k = 0; k < kNumQualityCriteria; ++k)
    w.criteria[static_cast<std::size_t>(k)] = {k % 2 ? Transform::Clip : Transform::Log1pClip, 1.0 + k, 0.1 * k};
  w.validation = {{"nested_loso_auc", 0.8}, {"sum_auc", std::nan("")}};
  return io::weightsJson(w);
}

// Each: a replacement in the valid file and the key its one-line error must name.
const std::vector<std::tuple<std::string, std::string, std::string>> kBadWeights = {
    {"\"weight\": 0.1", "\"weight\": \"heavy\"", "key 'criteria.c2.weight'"},
    {"\"weight\": 0.1", "\"weight\": null", "key 'criteria.c2.weight'"},
    {"\"clip_at\": 2.0", "\"clip_at\": [2]", "key 'criteria.c2.clip_at'"},
    {"\"transform\": \"clip\"", "\"transform\": \"square\"", "key 'criteria.c2.transform'"},
    {"\"intercept\": 1.5", "\"intercept\": 1e999", "not a weights file"},  // out of double range: not JSON
    {"\"intercept\": 1.5", "\"intercept\": true", "key 'intercept'"},
    {"\"intercept\": 1.5,", "", "key 'intercept'"},
    {"\"clip_level\": 0.9", "\"clip_level\": 1.5", "key 'clip_level'"},
    {"\"format\": \"gripsim-weights 1\"", "\"format\": \"gripsim-weights 2\"", "key 'format'"},
    {"\"campaign\": \"probe\"", "\"campaign\": 7", "key 'campaign'"},
    {"\"c2\": {", "\"c2x\": {", "key 'criteria.c2x'"},
    {"\"model\":", "\"frobnicate\": 1, \"model\":", "key 'frobnicate'"},
    {"\"nested_loso_auc\": 0.8", "\"nested_loso_auc\": \"good\"", "key 'validation.nested_loso_auc'"},
    {"\"transform\": \"clip\",", "\"transform\": \"clip\", \"scale\": 2,", "key 'criteria.c2.scale'"},
};

TEST(MalformedInputs, WeightsFilesWithWrongTypesMissingAndUnknownKeys) {
  Watchdog dog(60);
  Rng rng(8005);
  Tally t;
  const std::string base = validWeights();
  auto parse = [&](const std::string& label, const std::string& text, Expect e) {
    tryInput(dog, t, label, e, [&] { (void)io::parseWeights(text, "bad.json"); });
  };
  parse("the valid weights", base, Expect::Either);
  EXPECT_EQ(t.accepted, 1);
  for (const auto& [from, to, key] : kBadWeights) {
    std::string text = base;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    parse("weights " + to, text, Expect::Reject);
    try {
      (void)io::parseWeights(text, "bad.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "bad.json");
      EXPECT_EQ(e.problem().rfind(key, 0), 0u) << to << ": " << e.problem();
    }
  }
  for (const char* must : {"", "[]", "{}", "null", "{\"format\": \"gripsim-weights 1\"}", "{\"format\""})
    parse(std::string("must-reject ") + must, must, Expect::Reject);
  for (int i = 0; i < 100; ++i) parse("cut#" + std::to_string(i), base.substr(0, rng.next() % base.size()), Expect::Either);
  for (int i = 0; i < 100; ++i) {
    std::string s = base;
    for (int k = rng.integer(1, 4); k > 0; --k) s[rng.next() % s.size()] = static_cast<char>(rng.integer(1, 255));
    parse("edit#" + std::to_string(i), s, Expect::Either);
  }
  std::cout << "weights inputs: " << t.tried << " tried, " << t.rejected << " rejected, " << t.accepted << " accepted\n";
  addToTotal(t);
}

// Through the executable: a sample of every family, each with a deadline, each either exit 0
// or exactly one "gripsim: error: ..." line and exit 2; never a signal, never a hang.
TEST(MalformedInputs, TheExecutableGivesOneLineAndExitTwo) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built (core-only build)";
  Rng rng(8004);
  const fs::path dir = scratch("exe");
  const fs::path out = dir / "out";
  struct Case {
    std::vector<std::string> args;
    Expect expect;
  };
  std::vector<Case> cases;
  auto rank = [&](const std::string& label, const std::string& ext, const std::string& bytes, Expect e,
                  std::vector<std::string> extra = {}) {
    const fs::path p = dir / (label + ext);
    writeBytes(p, bytes);
    std::vector<std::string> a = {exe, "rank", p.string(), "--out", out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    cases.push_back({a, e});
  };
  std::vector<Expect> expects;
  const auto contours = contourFamilies(rng, expects);
  for (size_t i = 0; i < contours.size(); i += 8)
    rank("c" + std::to_string(i), i % 3 ? ".txt" : ".csv", contours[i].second, expects[i]);
  for (int i = 0; i < 20; ++i) {
    const std::string full = validImage(rng, ".png");
    rank("trunc" + std::to_string(i), ".png", full.substr(0, rng.next() % (full.size() - 1)), Expect::Reject,
         {"--size-mm", "60"});
  }
  for (int i = 0; i < 10; ++i) rank("rnd" + std::to_string(i), ".jpg", randomBytes(rng, 300), Expect::Reject, {"--size-mm", "60"});
  rank("noscale", ".png", validImage(rng, ".png"), Expect::Reject);
  fs::create_directories(dir / "folder.txt");
  for (const char* cmd : {"rank", "analyse", "draw", "simulate", "snapshot"}) {
    cases.push_back({{exe, cmd, (dir / "folder.txt").string()}, Expect::Reject});
    cases.push_back({{exe, cmd, (dir / "missing.txt").string()}, Expect::Reject});
    cases.push_back({{exe, cmd, ""}, Expect::Reject});
  }
  // Bad option values.
  for (const char* v : {"nan", "-1", "inf", "x", "1e400", ""}) {
    cases.push_back({{exe, "rank", "disk", "--mu", v, "--out", out.string()}, Expect::Reject});
    cases.push_back({{exe, "rank", "disk", "--pos-error-mm", v, "--out", out.string()}, Expect::Reject});
    cases.push_back({{exe, "rank", "disk", "--weight", v, "--out", out.string()}, Expect::Reject});
  }
  cases.push_back({{exe, "frobnicate"}, Expect::Reject});
  cases.push_back({{exe}, Expect::Reject});
  // Campaign files with wrong types (rejected before any trial runs).
  int k = 0;
  for (const std::string& v : kWrongValues) {
    std::string text = kCampaign;
    text.replace(text.find("seed: 3"), 7, "seed: " + v);
    const fs::path p = dir / ("camp" + std::to_string(k++) + ".yaml");
    writeBytes(p, text);
    cases.push_back({{exe, "campaign", p.string(), "--db", (dir / "never.db").string(), "-q"}, Expect::Reject});
  }
  writeBytes(dir / "empty.yaml", "");
  cases.push_back({{exe, "campaign", (dir / "empty.yaml").string(), "--db", (dir / "never.db").string()}, Expect::Reject});
  cases.push_back({{exe, "campaign", (dir / "folder.txt").string()}, Expect::Reject});
  cases.push_back({{exe, "campaign", "scenes/none.yaml", "--shard", "3/2"}, Expect::Reject});
  // Engines: a campaign's, and simulate's and snapshot's flags.
  std::string both = kCampaign;  // engines and physics: engine
  both.replace(both.find("  hold_s: 0.3\n"), 14, "  hold_s: 0.3\n  engine: mujoco\n");
  for (const std::string& text : {kCampaign + std::string("engines: [bullet, ode]\n"), kCampaign + std::string("engines: []\n"),
                                  kCampaign + std::string("engines: [mujoco, mujoco]\n"), both + "engines: [mujoco]\n"}) {
    const fs::path p = dir / ("engines" + std::to_string(k++) + ".yaml");
    writeBytes(p, text);
    cases.push_back({{exe, "campaign", p.string(), "--db", (dir / "never.db").string(), "-q"}, Expect::Reject});
  }
  for (const char* cmd : {"simulate", "snapshot"})
    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"--engine", "ode"}, {"--engine", ""}, {"--engine", "Bullet"}, {"--physics", "engine=ode"},
          {"--physics", "hold_s"}, {"--physics", "hold_s=lots"}, {"--physics", "warp=9"}, {"--physics", "hold_s=-1"},
          {"--physics", "solver_iterations=1.5"}, {"--physics", "=1"}, {"--time-step-ms", "50"},
          {"--time-step-ms", "-1"}, {"--time-step-ms", "nan"}, {"--solver-iterations", "0"},
          {"--solver-iterations", "1e9"}}) {
      std::vector<std::string> a{exe, cmd, "disk"};
      a.insert(a.end(), bad.begin(), bad.end());
      if (std::string(cmd) == "snapshot") a.insert(a.end(), {"--out", out.string()});
      cases.push_back({a, Expect::Reject});
    }
  // Weights files that are not weights files, for every command that takes --weights.
  {
    std::string text = validWeights();
    text.replace(text.find("\"weight\": 0.1"), 13, "\"weight\": \"heavy\"");
    writeBytes(dir / "bad_weights.json", text);
    writeBytes(dir / "junk_weights.json", randomBytes(rng, 200));
    for (const char* f : {"bad_weights.json", "junk_weights.json", "missing_weights.json"})
      for (const char* cmd : {"rank", "simulate", "snapshot"}) {
        std::vector<std::string> a{exe, cmd, "disk", "--weights", (dir / f).string()};
        if (std::string(cmd) != "simulate") a.insert(a.end(), {"--out", out.string()});
        cases.push_back({a, Expect::Reject});
      }
  }
  // Databases that are not databases.
  writeBytes(dir / "junk.db", randomBytes(rng, 5000));
  writeBytes(dir / "empty.db", "");
  for (const char* db : {"junk.db", "empty.db", "missing.db", "folder.txt"}) {
    cases.push_back({{exe, "export", (dir / db).string(), "--csv", "-"}, Expect::Reject});
    cases.push_back({{exe, "merge", (dir / (std::string("m_") + db)).string(), (dir / db).string()}, Expect::Reject});
  }

  long tried = 0, rejected = 0, accepted = 0;
  for (const auto& c : cases) {
    std::string label;
    for (size_t i = 1; i < c.args.size(); ++i) label += (i > 1 ? " " : "") + c.args[i];
    gripsim::testing::ProcessOptions po;
    po.timeout_s = 60;
    const auto r = gripsim::testing::runProcess(c.args, po);
    ++tried;
    ASSERT_FALSE(r.timed_out) << "HANG: " << label;
    ASSERT_TRUE(r.exited) << "CRASH (signal " << r.signal << "): " << label << "\n" << r.err;
    if (r.code == 0) {
      ++accepted;
      EXPECT_EQ(c.expect, Expect::Either) << label << ": accepted, should have been rejected";
      continue;
    }
    ++rejected;
    EXPECT_EQ(r.code, 2) << label << "\n" << r.err;
    EXPECT_TRUE(gripsim::testing::isOneLineError(r.err)) << label << ": stderr is not one error line:\n" << r.err;
  }
  std::cout << "executable inputs: " << tried << " tried, " << rejected << " rejected with exit 2, " << accepted
            << " accepted; 0 crashes, 0 hangs\n";
  addToTotal({tried, rejected, accepted});
  fs::remove_all(dir);
}

// Runs last (gtest keeps file order): the count the issue asks for.
TEST(MalformedInputs, ZCount) {
  std::cout << "malformed inputs tried: " << g_total.tried << " (" << g_total.rejected << " rejected, "
            << g_total.accepted << " accepted), 0 crashes, 0 hangs\n";
  if (::testing::GTEST_FLAG(filter) == "*") {
    EXPECT_GE(g_total.tried, 1000);
  }
}
