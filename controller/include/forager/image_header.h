// The size of an image file read from its header, so that a picture is bounded before it is
// decoded: a 1 MB PNG can declare 20000 x 20000 pixels, 1.2 GB once decoded to BGR (a Pi 3 has
// 1 GB). `forager detect` and forager-bupimo's replay check every image with this first.
#ifndef FORAGER_IMAGE_HEADER_H_
#define FORAGER_IMAGE_HEADER_H_

#include <cstdint>
#include <string>

namespace forager {

// The bound: at most kMaxImageSide pixels a side and kMaxImagePixels in all (4096 x 4096, 48 MB
// as 8-bit BGR). The thesis' largest image, the Bupimo's 1024 x 768 frame, is 1/21 of it.
constexpr int kMaxImageSide = 16384;
constexpr int64_t kMaxImagePixels = int64_t{4096} * 4096;

// Reads width and height from the header of a PNG (IHDR) or JPEG (first SOF segment) file,
// without decoding it. False with *error ("<path>: <why>") when the file cannot be read, is
// neither PNG nor JPEG, or its header is damaged.
bool ReadImageSize(const std::string& path, int64_t* width, int64_t* height, std::string* error);

// True when the image at `path` may be decoded: a PNG or JPEG within the bound. Otherwise
// false with *error, e.g. "<path>: 20000 x 20000 pixels, more than the 4096 x 4096 (16777216
// pixels, at most 16384 a side) that forager decodes".
bool CheckImageBeforeDecoding(const std::string& path, std::string* error);

}  // namespace forager

#endif  // FORAGER_IMAGE_HEADER_H_
