// The pixel stages of colour detection (thesis 4.5), as pure functions over cv::Mat.
//
// Thesis 4.5.1: the image is converted to HSV and thresholded per colour; no morphology; the
// external contours of the white blobs are taken and their spatial moments give each blob's
// centre (m10/m00, m01/m00) and area (m00, the area of the contour polygon through the blob's
// boundary pixel centres, so a filled w x h rectangle has area (w-1)(h-1)).
//
// Two implementations produce identical masks and hence identical blobs:
//  - per colour: one cv::inRange per colour (two for a hue range that wraps), as the thesis;
//  - single pass: ColourClassifier labels every pixel for all colours at once with three
//    256-entry lookup tables (a pixel is in colour k when bit k is set in h_lut[H] & s_lut[S] &
//    v_lut[V]), records which rows hold each colour, and contours only those rows. Its RGB
//    entry point fuses the HSV conversion into the same pass: it computes OpenCV's 8-bit
//    RGB->HSV integer formula (bit-exact; a test checks all 2^24 colours against cv::cvtColor)
//    and skips the hue of pixels whose saturation and value match no colour (grey floor, white,
//    black), so no HSV image is ever written.
#ifndef FORAGER_VISION_COLOUR_H_
#define FORAGER_VISION_COLOUR_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "forager/percept.h"
#include "forager/vision_params.h"

namespace forager {

// The pixel rectangle of a fractional region in a width x height image: columns
// [round(x * width), round((x + w) * width)), likewise rows; at least one pixel when the
// region is non-empty; clipped to the image.
cv::Rect RegionToPixels(const RegionRect& r, int width, int height);

// Thresholds an 8-bit HSV image (CV_8UC3, from cv::cvtColor(..., COLOR_RGB2HSV or
// COLOR_BGR2HSV)) for one colour: *mask becomes CV_8UC1, 255 inside the range, 0 outside.
void ThresholdColour(const cv::Mat& hsv, const ColourRange& colour, cv::Mat* mask);

// The blobs of a binary mask (CV_8UC1, non-zero = in): external contours, moments, centre and
// area in pixels; blobs with area < min_area are dropped; `offset` is added to every centre
// (pass the ROI's top-left corner when `mask` is a ROI). bearing and distance are left 0.
// `wraps_columns`: the mask's first and last columns are neighbours (a 360-degree image); a
// blob cut by that seam is reported once, its centre on the seam's side where most of it lies.
// Sorted by area, largest first (ties: larger y, then smaller x).
std::vector<Blob> BlobsOfMask(const cv::Mat& mask, double min_area, cv::Point offset = cv::Point(),
                              bool wraps_columns = false);

// Sorts blobs by area, largest first; ties by larger y, then smaller x (deterministic).
void SortBlobs(std::vector<Blob>* blobs);

// First and last row (inclusive) holding a colour; empty when first > last.
struct RowSpan {
  int first = 1;
  int last = 0;
  bool empty() const { return first > last; }
};

// The single-pass classifier of up to kMaxColours colours.
class ColourClassifier {
 public:
  ColourClassifier() = default;
  // Builds the lookup tables; colour k of `colours` gets label bit k. Colours past
  // kMaxColours are ignored.
  explicit ColourClassifier(const std::vector<ColourRange>& colours);

  int size() const { return size_; }
  static uint16_t Bit(int k) { return static_cast<uint16_t>(1u << k); }
  // The label of one HSV pixel (bit k set when it is in colour k).
  uint16_t Label(uint8_t h, uint8_t s, uint8_t v) const { return h_[h] & s_[s] & v_[v]; }

  // Labels every pixel of an 8-bit HSV image: *labels becomes CV_16UC1; (*spans)[k] is the
  // row span holding colour k.
  void Classify(const cv::Mat& hsv, cv::Mat* labels, std::vector<RowSpan>* spans) const;

  // The same labels straight from an 8-bit RGB or BGR image (CV_8UC3; bgr = true for BGR),
  // without an HSV image: equal to Classify(cvtColor(image, COLOR_RGB2HSV or COLOR_BGR2HSV)).
  void ClassifyColour(const cv::Mat& image, bool bgr, cv::Mat* labels,
                      std::vector<RowSpan>* spans) const;

  // OpenCV's 8-bit RGB->HSV conversion of one pixel (hue 0..180, as cv::cvtColor).
  static void RgbToHsv(int r, int g, int b, uint8_t* h, uint8_t* s, uint8_t* v);

 private:
  template <bool kBgr>
  void ClassifyColourImpl(const cv::Mat& image, cv::Mat* labels, std::vector<RowSpan>* spans) const;

  int size_ = 0;
  uint16_t h_[256] = {};
  uint16_t s_[256] = {};
  uint16_t v_[256] = {};
};

// Writes the mask of label bit k over rows [span.first, span.last] of `labels` into *mask
// (CV_8UC1, span rows x labels.cols, 255 where the bit is set).
void MaskFromLabels(const cv::Mat& labels, int k, RowSpan span, cv::Mat* mask);

// Number of pixels of `labels` in `rect` with bit k set.
int CountLabel(const cv::Mat& labels, int k, const cv::Rect& rect);

}  // namespace forager

#endif  // FORAGER_VISION_COLOUR_H_
