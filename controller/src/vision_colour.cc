#include "forager/vision_colour.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace forager {
namespace {

// OpenCV's fixed-point tables for 8-bit RGB->HSV (imgproc color_hsv: hsv_shift = 12,
// sdiv[v] = round(255 * 2^12 / v), hdiv[d] = round(180 * 2^12 / (6 d)), both 0 at 0).
constexpr int kHsvShift = 12;

struct HsvTables {
  int sdiv[256];
  int hdiv[256];
  HsvTables() {
    sdiv[0] = hdiv[0] = 0;
    for (int i = 1; i < 256; ++i) {
      sdiv[i] = cvRound((255 << kHsvShift) / (1. * i));
      hdiv[i] = cvRound((180 << kHsvShift) / (6. * i));
    }
  }
};

const HsvTables& Tables() {
  static const HsvTables tables;
  return tables;
}

// Hue (0..180, a valid index of the 256-entry tables) of a pixel with maximum v, range diff = v -
// min, as OpenCV computes it.
inline int Hue(int r, int g, int b, int v, int diff, const HsvTables& t) {
  const int vr = v == r ? -1 : 0;
  const int vg = v == g ? -1 : 0;
  int h = (vr & (g - b)) + (~vr & ((vg & (b - r + 2 * diff)) + ((~vg) & (r - g + 4 * diff))));
  h = (h * t.hdiv[diff] + (1 << (kHsvShift - 1))) >> kHsvShift;
  h += h < 0 ? 180 : 0;
  return h;
}

}  // namespace

cv::Rect RegionToPixels(const RegionRect& r, int width, int height) {
  int x0 = static_cast<int>(std::lround(r.x * width));
  int y0 = static_cast<int>(std::lround(r.y * height));
  int x1 = static_cast<int>(std::lround((r.x + r.width) * width));
  int y1 = static_cast<int>(std::lround((r.y + r.height) * height));
  x0 = std::clamp(x0, 0, width);
  y0 = std::clamp(y0, 0, height);
  x1 = std::clamp(x1, 0, width);
  y1 = std::clamp(y1, 0, height);
  // A non-empty region covers at least one pixel.
  if (r.width > 0 && x1 <= x0 && width > 0) {
    x1 = std::min(x0 + 1, width);
    x0 = x1 - 1;
  }
  if (r.height > 0 && y1 <= y0 && height > 0) {
    y1 = std::min(y0 + 1, height);
    y0 = y1 - 1;
  }
  if (x1 <= x0 || y1 <= y0) return cv::Rect();
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

void ThresholdColour(const cv::Mat& hsv, const ColourRange& colour, cv::Mat* mask) {
  const Hsv& lo = colour.lower;
  const Hsv& hi = colour.upper;
  if (!colour.WrapsHue()) {
    cv::inRange(hsv, cv::Scalar(lo.h, lo.s, lo.v), cv::Scalar(hi.h, hi.s, hi.v), *mask);
    return;
  }
  // Hue wraps through 179/0 (red): the union of [lower.h, 179] and [0, upper.h].
  cv::Mat upper_part;
  cv::inRange(hsv, cv::Scalar(lo.h, lo.s, lo.v), cv::Scalar(255, hi.s, hi.v), upper_part);
  cv::inRange(hsv, cv::Scalar(0, lo.s, lo.v), cv::Scalar(hi.h, hi.s, hi.v), *mask);
  cv::bitwise_or(*mask, upper_part, *mask);
}

void SortBlobs(std::vector<Blob>* blobs) {
  std::sort(blobs->begin(), blobs->end(), [](const Blob& a, const Blob& b) {
    if (a.area != b.area) return a.area > b.area;
    if (a.y != b.y) return a.y > b.y;
    return a.x < b.x;
  });
}

std::vector<Blob> BlobsOfMask(const cv::Mat& mask, double min_area, cv::Point offset,
                              bool wraps_columns) {
  std::vector<Blob> blobs;
  if (mask.empty()) return blobs;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, offset);

  // Per contour: area and centre (a one-pixel-wide blob has no polygon area: the mean of its
  // contour points), before any merging or dropping.
  struct Piece {
    double area = 0, x = 0, y = 0;
  };
  std::vector<Piece> pieces(contours.size());
  for (size_t i = 0; i < contours.size(); ++i) {
    const cv::Moments m = cv::moments(contours[i]);
    Piece& p = pieces[i];
    p.area = m.m00;
    if (m.m00 > 0) {
      p.x = m.m10 / m.m00;
      p.y = m.m01 / m.m00;
    } else {
      for (const cv::Point& q : contours[i]) {
        p.x += q.x;
        p.y += q.y;
      }
      p.x /= static_cast<double>(contours[i].size());
      p.y /= static_cast<double>(contours[i].size());
    }
  }

  // A 360-degree image's first and last columns are neighbours: an object on the seam is cut
  // into a piece touching column 0 and one touching the last column. Pieces whose edge pixels
  // touch across the seam (8-connected: rows one apart) are one blob.
  std::vector<int> group(contours.size());
  for (size_t i = 0; i < group.size(); ++i) group[i] = static_cast<int>(i);
  const auto root = [&](int i) {
    while (group[i] != i) i = group[i] = group[group[i]];
    return i;
  };
  const int last = mask.cols - 1;
  if (wraps_columns && last > 0) {
    const auto piece_at = [&](int col, int row) {
      const cv::Point pt(col + offset.x, row + offset.y);
      for (size_t i = 0; i < contours.size(); ++i) {
        const cv::Rect r = cv::boundingRect(contours[i]);
        if (r.contains(pt) && cv::pointPolygonTest(contours[i], pt, false) >= 0) {
          return static_cast<int>(i);
        }
      }
      return -1;
    };
    for (int row = 0; row < mask.rows; ++row) {
      if (mask.at<uint8_t>(row, 0) == 0) continue;
      for (int r2 = std::max(0, row - 1); r2 <= std::min(mask.rows - 1, row + 1); ++r2) {
        if (mask.at<uint8_t>(r2, last) == 0) continue;
        const int a = piece_at(0, row), b = piece_at(last, r2);
        if (a >= 0 && b >= 0 && root(a) != root(b)) group[root(a)] = root(b);
      }
    }
  }

  // One blob per group: areas add up; centres are area-weighted, the pieces on the seam's
  // right side counted one image width to the left, the result wrapped into the image.
  std::vector<int> members(contours.size(), 0);
  for (size_t i = 0; i < group.size(); ++i) ++members[root(static_cast<int>(i))];
  std::vector<Piece> merged(contours.size());
  std::vector<double> weight(contours.size(), 0);
  const double width = mask.cols;
  for (size_t i = 0; i < contours.size(); ++i) {
    const int g = root(static_cast<int>(i));
    const Piece& p = pieces[i];
    double x = p.x;
    if (members[g] > 1 && x - offset.x > width / 2) x -= width;
    const double w = p.area > 0 ? p.area : 1e-6;
    merged[g].area += p.area;
    merged[g].x += w * x;
    merged[g].y += w * p.y;
    weight[g] += w;
  }
  blobs.reserve(contours.size());
  for (size_t g = 0; g < contours.size(); ++g) {
    if (weight[g] == 0) continue;  // not a group's root
    if (merged[g].area < min_area) continue;
    Blob b;
    b.area = merged[g].area;
    b.x = merged[g].x / weight[g];
    b.y = merged[g].y / weight[g];
    if (b.x < offset.x - 0.5) b.x += width;
    blobs.push_back(b);
  }
  SortBlobs(&blobs);
  return blobs;
}

ColourClassifier::ColourClassifier(const std::vector<ColourRange>& colours) {
  size_ = std::min(static_cast<int>(colours.size()), kMaxColours);
  for (int k = 0; k < size_; ++k) {
    const ColourRange& c = colours[k];
    const uint16_t bit = Bit(k);
    for (int i = 0; i < 256; ++i) {
      const bool h_in =
          c.WrapsHue() ? (i >= c.lower.h || i <= c.upper.h) : (i >= c.lower.h && i <= c.upper.h);
      if (h_in) h_[i] |= bit;
      if (i >= c.lower.s && i <= c.upper.s) s_[i] |= bit;
      if (i >= c.lower.v && i <= c.upper.v) v_[i] |= bit;
    }
  }
}

void ColourClassifier::Classify(const cv::Mat& hsv, cv::Mat* labels,
                                std::vector<RowSpan>* spans) const {
  CV_Assert(hsv.type() == CV_8UC3);
  labels->create(hsv.rows, hsv.cols, CV_16UC1);
  spans->assign(size_, RowSpan());
  const int cols = hsv.cols;
  for (int y = 0; y < hsv.rows; ++y) {
    const uint8_t* p = hsv.ptr<uint8_t>(y);
    uint16_t* l = labels->ptr<uint16_t>(y);
    uint16_t any = 0;
    for (int x = 0; x < cols; ++x, p += 3) {
      const uint16_t label = h_[p[0]] & s_[p[1]] & v_[p[2]];
      l[x] = label;
      any |= label;
    }
    // Row bookkeeping, once per row: which colours appear in it.
    while (any != 0) {
      const int k = __builtin_ctz(any);
      any = static_cast<uint16_t>(any & (any - 1));
      RowSpan& s = (*spans)[k];
      if (s.empty()) s.first = y;
      s.last = y;
    }
  }
}

void ColourClassifier::RgbToHsv(int r, int g, int b, uint8_t* h, uint8_t* s, uint8_t* v) {
  const HsvTables& t = Tables();
  const int vmax = std::max(r, std::max(g, b));
  const int vmin = std::min(r, std::min(g, b));
  const int diff = vmax - vmin;
  *s = static_cast<uint8_t>((diff * t.sdiv[vmax] + (1 << (kHsvShift - 1))) >> kHsvShift);
  *h = cv::saturate_cast<uint8_t>(Hue(r, g, b, vmax, diff, t));
  *v = static_cast<uint8_t>(vmax);
}

namespace {

// Whether the 24 bytes at p equal the 24 bytes at p - 3 (eight pixels, each the one before it).
inline bool SameAsThreeBefore24(const uint8_t* p) {
  uint64_t a[3], b[3];
  std::memcpy(a, p, 24);
  std::memcpy(b, p - 3, 24);
  return ((a[0] ^ b[0]) | (a[1] ^ b[1]) | (a[2] ^ b[2])) == 0;
}

}  // namespace

template <bool kBgr>
void ColourClassifier::ClassifyColourImpl(const cv::Mat& image, cv::Mat* labels,
                                          std::vector<RowSpan>* spans) const {
  labels->create(image.rows, image.cols, CV_16UC1);
  spans->assign(size_, RowSpan());
  const HsvTables& t = Tables();
  const int cols = image.cols;
  // Rendered and real images repeat colours: a small direct-mapped memo of colour -> label
  // skips the arithmetic for most pixels. Keys are 0xRRGGBB with bit 24 set (0 = empty).
  constexpr int kMemoBits = 10;
  uint32_t memo_key[1 << kMemoBits] = {};
  uint16_t memo_label[1 << kMemoBits];
  for (int y = 0; y < image.rows; ++y) {
    const uint8_t* p = image.ptr<uint8_t>(y);
    uint16_t* l = labels->ptr<uint16_t>(y);
    uint16_t any = 0;
    uint32_t run_key = 0;  // no pixel's key (bit 24 is always set)
    uint16_t run_label = 0;
    for (int x = 0; x < cols; ++x, p += 3) {
      // Eight pixels at once where they all repeat the one before them (most of a rendered
      // image: nine pixels in ten of the thesis scenes' lie in such groups): their bytes equal
      // the bytes three before them.
      while (run_key != 0 && x + 8 <= cols && SameAsThreeBefore24(p)) {
        const uint64_t one = run_label;
        const uint64_t four = one | one << 16 | one << 32 | one << 48;
        std::memcpy(l + x, &four, 8);
        std::memcpy(l + x + 4, &four, 8);
        x += 8;
        p += 24;
      }
      if (x >= cols) break;
      const int r = p[kBgr ? 2 : 0];
      const int g = p[1];
      const int b = p[kBgr ? 0 : 2];
      const uint32_t key = (1u << 24) | (static_cast<uint32_t>(r) << 16) |
                           (static_cast<uint32_t>(g) << 8) | static_cast<uint32_t>(b);
      // Runs of one colour along a row (sky, floor, walls, bodies) need no lookup at all.
      if (key == run_key) {
        l[x] = run_label;
        continue;
      }
      const uint32_t slot = (key * 2654435761u) >> (32 - kMemoBits);
      uint16_t label;
      if (memo_key[slot] == key) {
        label = memo_label[slot];
      } else {
        const int v = std::max(r, std::max(g, b));
        const int diff = v - std::min(r, std::min(g, b));
        const int s = (diff * t.sdiv[v] + (1 << (kHsvShift - 1))) >> kHsvShift;
        label = s_[s] & v_[v];
        // The hue only where saturation and value leave a colour possible.
        if (label != 0) label &= h_[Hue(r, g, b, v, diff, t)];
        memo_key[slot] = key;
        memo_label[slot] = label;
      }
      l[x] = label;
      any |= label;
      run_key = key;
      run_label = label;
    }
    while (any != 0) {
      const int k = __builtin_ctz(any);
      any = static_cast<uint16_t>(any & (any - 1));
      RowSpan& span = (*spans)[k];
      if (span.empty()) span.first = y;
      span.last = y;
    }
  }
}

void ColourClassifier::ClassifyColour(const cv::Mat& image, bool bgr, cv::Mat* labels,
                                      std::vector<RowSpan>* spans) const {
  CV_Assert(image.type() == CV_8UC3);
  if (bgr) {
    ClassifyColourImpl<true>(image, labels, spans);
  } else {
    ClassifyColourImpl<false>(image, labels, spans);
  }
}

void MaskFromLabels(const cv::Mat& labels, int k, RowSpan span, cv::Mat* mask) {
  CV_Assert(labels.type() == CV_16UC1);
  if (span.empty()) {
    mask->release();
    return;
  }
  const int rows = span.last - span.first + 1;
  mask->create(rows, labels.cols, CV_8UC1);
  const uint16_t bit = ColourClassifier::Bit(k);
  for (int r = 0; r < rows; ++r) {
    const uint16_t* l = labels.ptr<uint16_t>(span.first + r);
    uint8_t* m = mask->ptr<uint8_t>(r);
    for (int x = 0; x < labels.cols; ++x) m[x] = (l[x] & bit) ? 255 : 0;
  }
}

int CountLabel(const cv::Mat& labels, int k, const cv::Rect& rect) {
  CV_Assert(labels.type() == CV_16UC1);
  const cv::Rect r = rect & cv::Rect(0, 0, labels.cols, labels.rows);
  const uint16_t bit = ColourClassifier::Bit(k);
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uint16_t* l = labels.ptr<uint16_t>(y);
    for (int x = r.x; x < r.x + r.width; ++x) n += (l[x] & bit) != 0;
  }
  return n;
}

}  // namespace forager
