// Silhouette images (README "Shapes"): Otsu binarisation, background = the class covering
// most of the border, outer contour of the largest object, y flipped to counter-clockwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "io_util.hpp"
#include "silhouette.hpp"

namespace gripsim::io {
namespace detail {
namespace {

// Outline of an object whose size is beyond what any hand grasps: a wrong scale.
constexpr double kMinObjectMm = 1.0;
constexpr double kMaxObjectMm = 5000.0;

struct Traced {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  int best = -1;         // largest outer contour
  int objects = 0;       // outer contours
  int holes = 0;         // holes of the largest
  double best_area = 0;  // px^2, of the polygon through pixel centres
  double other_area = 0;
};

Traced trace(const cv::Mat& mask) {
  Traced t;
  // A background frame, so that objects touching the image border are traced like others.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::findContours(padded, t.contours, t.hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE,
                   cv::Point(-1, -1));
  for (int i = 0; i < static_cast<int>(t.contours.size()); ++i) {
    if (t.hierarchy[i][3] >= 0) continue;  // a hole
    ++t.objects;
    const double a = cv::contourArea(t.contours[i]);
    if (t.best < 0 || a > t.best_area) {
      if (t.best >= 0) t.other_area += t.best_area;
      t.best = i, t.best_area = a;
    } else {
      t.other_area += a;
    }
  }
  if (t.best >= 0)
    for (int h = t.hierarchy[t.best][2]; h >= 0; h = t.hierarchy[h][0]) ++t.holes;
  return t;
}

// A boundary that visits a pixel twice (one-pixel-wide parts, diagonal pinches) is not a
// simple polygon.
bool touchesItself(std::vector<cv::Point> chain) {
  std::sort(chain.begin(), chain.end(),
            [](const cv::Point& a, const cv::Point& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return std::adjacent_find(chain.begin(), chain.end()) != chain.end();
}

// Removes parts thinner than 3 px (opening) and widens diagonal pinches (2x2 checkerboards)
// so that the boundary through pixel centres becomes a simple polygon.
cv::Mat cleanMask(const cv::Mat& mask) {
  cv::Mat m;
  cv::morphologyEx(mask, m, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  // Each pass can create new pinches next to the ones it widened; real images settle in one
  // or two passes, and the caller checks the result, so a bounded number is enough.
  bool changed = true;
  for (int pass = 0; changed && pass < 8; ++pass) {
    changed = false;
    for (int y = 0; y + 1 < m.rows; ++y) {
      uchar* r0 = m.ptr<uchar>(y);
      uchar* r1 = m.ptr<uchar>(y + 1);
      for (int x = 0; x + 1 < m.cols; ++x) {
        const bool a = r0[x], b = r0[x + 1], c = r1[x], d = r1[x + 1];
        if (a == d && b == c && a != b) {
          r0[x] = r0[x + 1] = r1[x] = r1[x + 1] = 255;
          changed = true;
        }
      }
    }
  }
  return m;
}

std::string percent(double v) {
  std::ostringstream s;
  s.precision(v < 10 ? 2 : 3);
  s << v << "%";
  return s.str();
}

}  // namespace

Outline largestOutline(const cv::Mat& mask_in, const std::string& source, LoadNotes* notes) {
  cv::Mat mask = mask_in != 0;
  Traced t = trace(mask);
  if (t.best < 0 || t.best_area <= 0)
    throw InputError(source, "no object found (the silhouette is empty or only lines of pixels)");
  bool cleaned = false;
  if (touchesItself(t.contours[t.best])) {
    t = trace(cleanMask(mask));
    cleaned = true;
    if (t.best < 0 || t.best_area <= 0)
      throw InputError(source, "no object thicker than 3 pixels found");
    if (touchesItself(t.contours[t.best]))
      throw InputError(source, "the object's outline touches itself even after removing parts "
                               "thinner than 3 pixels");
  }
  std::vector<std::string> lines;
  if (cleaned)
    lines.push_back("parts thinner than 3 pixels removed so that the outline does not touch itself");
  if (t.objects > 1)
    lines.push_back("took the largest of " + std::to_string(t.objects) +
                    " objects (the others together cover " +
                    percent(100.0 * t.other_area / t.best_area) + " of its area)");
  if (t.holes > 0)
    lines.push_back(std::to_string(t.holes) + (t.holes == 1 ? " hole" : " holes") +
                    " ignored: the outer contour is the grasping contour");
  if (notes) notes->lines.insert(notes->lines.end(), lines.begin(), lines.end());

  Outline out;
  out.chain = std::move(t.contours[t.best]);
  // Pixel-centre chains have a vertex per pixel; half a pixel keeps every step's shape.
  cv::approxPolyDP(out.chain, out.simplified, 0.5, true);
  const cv::Rect box = cv::boundingRect(out.chain);
  out.extent_px = std::max(box.width, box.height) - 1;
  return out;
}

Contour contourFromOutline(const Outline& outline,
                           const std::function<Vec2(const cv::Point&)>& px_to_mm,
                           const std::string& source) {
  auto convert = [&](const std::vector<cv::Point>& pts) {
    std::vector<Vec2> v;
    v.reserve(pts.size());
    for (const cv::Point& p : pts) v.push_back(px_to_mm(p));
    return v;
  };
  if (outline.simplified.size() >= 3) {
    try {
      return makeContour(convert(outline.simplified), source);
    } catch (const InputError&) {
      // Simplification may bring two sides of a narrow part together; the full chain is
      // simple (checked when it was traced), so it is the fallback.
    }
  }
  return makeContour(convert(outline.chain), source);
}

std::string objectSizeProblem(double extent_mm) {
  if (extent_mm >= kMinObjectMm && extent_mm <= kMaxObjectMm) return "";
  std::ostringstream s;
  s << "the object would be " << extent_mm << " mm across: absurd scale (expected "
    << kMinObjectMm << " to " << kMaxObjectMm << " mm)";
  return s.str();
}

void checkObjectSize(double extent_mm, const std::string& source) {
  if (const std::string problem = objectSizeProblem(extent_mm); !problem.empty())
    throw InputError(source, problem);
}

}  // namespace detail

namespace {

// libpng and libjpeg print their own complaints on stderr when they meet a truncated file;
// catching the usual case (the end marker is missing) first keeps the error on one line.
void checkNotTruncated(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (!in || size < 0) throw InputError(path, "cannot be opened for reading");
  std::string head(8, '\0');
  in.seekg(0);
  in.read(head.data(), 8);
  head.resize(static_cast<size_t>(in.gcount()));
  const std::streamoff tail_size = std::min<std::streamoff>(size, 1024);
  std::string tail(static_cast<size_t>(tail_size), '\0');
  in.seekg(size - tail_size);
  in.read(tail.data(), tail_size);
  if (head == "\x89PNG\r\n\x1a\n" && tail.find("IEND") == std::string::npos)
    throw InputError(path, "truncated PNG (no IEND chunk at the end)");
  if (head.rfind("\xff\xd8\xff", 0) == 0 && tail.find("\xff\xd9") == std::string::npos)
    throw InputError(path, "truncated JPEG (no end-of-image marker)");
}

// Decoders report problems through OpenCV's log as well as by returning nothing; the caller
// reports them on one line, so the log stays quiet while an image is decoded.
struct QuietOpenCvLog {
  QuietOpenCvLog() : previous(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCvLog() { cv::utils::logging::setLogLevel(previous); }
  QuietOpenCvLog(const QuietOpenCvLog&) = delete;
  QuietOpenCvLog& operator=(const QuietOpenCvLog&) = delete;
  cv::utils::logging::LogLevel previous;
};

// libpng prints what it finds wrong in a corrupt file straight to stderr; the loader reports
// the failure itself, on one line, so stderr points at /dev/null during decoding. Decoding
// happens while a command loads its shape, before any worker threads; the lock keeps two
// loaders from restoring each other's descriptor.
class SilencedStderr {
public:
  SilencedStderr() : lock_(mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null_fd >= 0) ::dup2(null_fd, STDERR_FILENO);
    if (null_fd >= 0) ::close(null_fd);
  }
  ~SilencedStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  SilencedStderr(const SilencedStderr&) = delete;
  SilencedStderr& operator=(const SilencedStderr&) = delete;

private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

// 8-bit grey levels of a decoded image. A silhouette saved with a transparent background
// carries the object in its alpha channel (its colours may be uniform): use the alpha then.
cv::Mat toGray8(const cv::Mat& raw) {
  if (raw.empty()) return raw;
  cv::Mat img = raw;
  if (img.channels() == 4) {
    cv::Mat alpha;
    cv::extractChannel(img, alpha, 3);
    double lo = 0, hi = 0;
    cv::minMaxLoc(alpha, &lo, &hi);
    if (lo != hi) {
      img = alpha;
    } else {
      cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
    }
  } else if (img.channels() == 3) {
    cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  } else if (img.channels() != 1) {
    return cv::Mat();
  }
  if (img.depth() == CV_8U) return img;
  cv::Mat out;
  if (img.depth() == CV_16U) {
    img.convertTo(out, CV_8U, 1.0 / 257.0);
  } else {
    cv::normalize(img, out, 0, 255, cv::NORM_MINMAX, CV_8U);  // float or signed data
  }
  return out;
}

}  // namespace

Contour readSilhouetteImage(const std::string& path, const ImageScale& scale, LoadNotes* notes) {
  requireRegularFile(path);
  const bool has_px = scale.mm_per_px != 0, has_size = scale.size_mm != 0;
  if (has_px == has_size)
    throw InputError(path, has_px ? "needs --mm-per-px or --size-mm, not both"
                                  : "needs --mm-per-px or --size-mm (an image has no scale)");
  if (has_px && !(scale.mm_per_px > 0 && std::isfinite(scale.mm_per_px)))
    throw InputError(path, "--mm-per-px must be a positive number");
  if (has_size && !(scale.size_mm > 0 && std::isfinite(scale.size_mm)))
    throw InputError(path, "--size-mm must be a positive number");
  if (has_size) detail::checkObjectSize(scale.size_mm, path);

  cv::Mat raw;
  {
    const QuietOpenCvLog quiet;
    if (!cv::haveImageReader(path)) throw InputError(path, "not an image format OpenCV can read");
    checkNotTruncated(path);
    try {
      const SilencedStderr silenced;
      raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      raw.release();
    }
  }
  const cv::Mat gray = toGray8(raw);
  if (gray.empty()) throw InputError(path, "cannot decode the image (truncated or corrupt)");
  if (gray.rows < 3 || gray.cols < 3) throw InputError(path, "image is smaller than 3 x 3 pixels");
  // A silhouette needs no more; beyond it cleaning and tracing the mask take tens of seconds (a
  // 952-byte JPEG declaring 12056 x 14895 pixels took 26 s, found by the image fuzzer; its
  // decoding alone still takes 7 s, which OpenCV 4.6 offers no header read to avoid).
  constexpr double kMaxMegapixels = 40;
  if (double(gray.rows) * gray.cols > kMaxMegapixels * 1e6)
    throw InputError(path, "image is " + std::to_string(gray.cols) + " x " + std::to_string(gray.rows) +
                               " pixels; at most 40 megapixels are read: downscale it");

  cv::Mat bin;
  cv::threshold(gray, bin, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  // The background is the class covering most of the border: white-on-black silhouettes and
  // dark objects photographed on white both work.
  size_t border = 0, border_white = 0;
  for (int y = 0; y < bin.rows; ++y) {
    const bool edge_row = y == 0 || y == bin.rows - 1;
    for (int x = 0; x < bin.cols; x += edge_row ? 1 : bin.cols - 1) {
      ++border;
      border_white += bin.at<uchar>(y, x) != 0;
    }
  }
  if (2 * border_white > border) cv::bitwise_not(bin, bin);

  const detail::Outline outline = detail::largestOutline(bin, path, notes);
  if (outline.extent_px < 2)
    throw InputError(path, "the largest object is under 3 pixels across");
  const double mm_per_px = has_px ? scale.mm_per_px : scale.size_mm / outline.extent_px;
  detail::checkObjectSize(outline.extent_px * mm_per_px, path);
  const double rows = gray.rows;
  return detail::contourFromOutline(
      outline,
      [&](const cv::Point& p) { return Vec2(p.x * mm_per_px, (rows - 1 - p.y) * mm_per_px); },
      path);
}

}  // namespace gripsim::io
