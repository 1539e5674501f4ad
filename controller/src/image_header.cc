#include "forager/image_header.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace forager {
namespace {

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

uint32_t Be32(const unsigned char* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}
uint32_t Be16(const unsigned char* p) { return (uint32_t{p[0]} << 8) | p[1]; }

bool ReadPng(FILE* f, int64_t* width, int64_t* height, std::string* why) {
  // Signature (8), then the first chunk: length 13, "IHDR", width, height (big-endian).
  unsigned char h[24];
  if (std::fread(h, 1, sizeof(h), f) != sizeof(h) || Be32(h + 8) != 13 ||
      std::memcmp(h + 12, "IHDR", 4) != 0) {
    *why = "damaged PNG header (no IHDR chunk first)";
    return false;
  }
  *width = Be32(h + 16);
  *height = Be32(h + 20);
  return true;
}

bool ReadJpeg(FILE* f, int64_t* width, int64_t* height, std::string* why) {
  // Segments after SOI (FF D8): FF, marker, big-endian length (including itself), data. The
  // first start-of-frame segment (C0..CF but C4 DHT, C8 JPG, CC DAC) holds the size.
  if (std::fseek(f, 2, SEEK_SET) != 0) return false;
  for (;;) {
    int c = std::fgetc(f);
    if (c != 0xFF) break;
    int marker;
    do marker = std::fgetc(f);
    while (marker == 0xFF);  // fill bytes
    if (marker == EOF || marker == 0xD9 || marker == 0xDA) break;  // EOI, SOS: no frame header
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    unsigned char len[2];
    if (std::fread(len, 1, 2, f) != 2 || Be16(len) < 2) break;
    const long body = static_cast<long>(Be16(len)) - 2;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
                     marker != 0xCC;
    if (sof) {
      unsigned char s[5];  // precision, height, width
      if (body < 5 || std::fread(s, 1, sizeof(s), f) != sizeof(s)) break;
      *height = Be16(s + 1);
      *width = Be16(s + 3);
      if (*height == 0) {
        *why = "JPEG whose height is given after the image data (DNL) is not supported";
        return false;
      }
      return true;
    }
    if (std::fseek(f, body, SEEK_CUR) != 0) break;
  }
  *why = "damaged JPEG header (no frame header before the image data)";
  return false;
}

}  // namespace

bool ReadImageSize(const std::string& path, int64_t* width, int64_t* height, std::string* error) {
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (f == nullptr) {
    *error = path + ": " + std::strerror(errno);
    return false;
  }
  unsigned char magic[8] = {0};
  const size_t n = std::fread(magic, 1, sizeof(magic), f.get());
  std::rewind(f.get());
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::string why;
  bool ok = false;
  if (n == 8 && std::memcmp(magic, kPng, 8) == 0) {
    ok = ReadPng(f.get(), width, height, &why);
  } else if (n >= 3 && magic[0] == 0xFF && magic[1] == 0xD8 && magic[2] == 0xFF) {
    ok = ReadJpeg(f.get(), width, height, &why);
  } else {
    why = "not a PNG or JPEG image";
  }
  if (!ok) *error = path + ": " + why;
  return ok;
}

bool CheckImageBeforeDecoding(const std::string& path, std::string* error) {
  int64_t width = 0, height = 0;
  if (!ReadImageSize(path, &width, &height, error)) return false;
  if (width <= 0 || height <= 0) {
    *error = path + ": the header says " + std::to_string(width) + " x " + std::to_string(height) +
             " pixels";
    return false;
  }
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    *error = path + ": " + std::to_string(width) + " x " + std::to_string(height) +
             " pixels, more than the 4096 x 4096 (" + std::to_string(kMaxImagePixels) +
             " pixels, at most " + std::to_string(kMaxImageSide) +
             " a side) that forager decodes";
    return false;
  }
  return true;
}

}  // namespace forager
