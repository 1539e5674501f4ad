// Image sizes read from headers before decoding (issue 17, item 13).
#include "forager/image_header.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace forager {
namespace {

void Put32(std::vector<unsigned char>* b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b->push_back(static_cast<unsigned char>(v >> s));
}

// The first 33 bytes of a PNG: signature and IHDR (8-bit RGB); no image data follows.
std::vector<unsigned char> PngHeader(uint32_t width, uint32_t height) {
  std::vector<unsigned char> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Put32(&b, 13);
  for (char c : std::string("IHDR")) b.push_back(static_cast<unsigned char>(c));
  Put32(&b, width);
  Put32(&b, height);
  for (unsigned char c : {8, 2, 0, 0, 0}) b.push_back(c);
  Put32(&b, 0);  // CRC: not checked by the header read
  return b;
}

// SOI, an APP0 segment, then SOF0 with the size.
std::vector<unsigned char> JpegHeader(uint16_t width, uint16_t height) {
  std::vector<unsigned char> b = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x06, 'J', 'F', 'I', 'F'};
  for (unsigned char c : {0xFF, 0xFF, 0xC0, 0x00, 0x11, 0x08}) b.push_back(c);  // fill byte too
  b.push_back(static_cast<unsigned char>(height >> 8));
  b.push_back(static_cast<unsigned char>(height));
  b.push_back(static_cast<unsigned char>(width >> 8));
  b.push_back(static_cast<unsigned char>(width));
  for (int i = 0; i < 10; ++i) b.push_back(0);
  return b;
}

std::string Write(const std::string& name, const std::vector<unsigned char>& bytes) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  return path;
}

TEST(ImageHeaderTest, PngAndJpegSizesFromTheHeaderAlone) {
  int64_t w = 0, h = 0;
  std::string error;
  ASSERT_TRUE(ReadImageSize(Write("h.png", PngHeader(1024, 768)), &w, &h, &error)) << error;
  EXPECT_EQ(w, 1024);
  EXPECT_EQ(h, 768);
  ASSERT_TRUE(ReadImageSize(Write("h.jpg", JpegHeader(640, 480)), &w, &h, &error)) << error;
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
}

TEST(ImageHeaderTest, TheBoundIsCheckedBeforeDecoding) {
  std::string error;
  EXPECT_TRUE(CheckImageBeforeDecoding(Write("ok.png", PngHeader(4096, 4096)), &error)) << error;
  const std::string big = Write("big.png", PngHeader(20000, 20000));
  EXPECT_FALSE(CheckImageBeforeDecoding(big, &error));
  EXPECT_EQ(error, big + ": 20000 x 20000 pixels, more than the 4096 x 4096 (16777216 pixels, "
                         "at most 16384 a side) that forager decodes");
  EXPECT_FALSE(CheckImageBeforeDecoding(Write("wide.png", PngHeader(16385, 1)), &error));
  EXPECT_FALSE(CheckImageBeforeDecoding(Write("huge.jpg", JpegHeader(65535, 65535)), &error));
  EXPECT_FALSE(CheckImageBeforeDecoding(Write("zero.png", PngHeader(0, 10)), &error));
  EXPECT_NE(error.find("the header says 0 x 10 pixels"), std::string::npos) << error;
}

TEST(ImageHeaderTest, OtherFilesAreNamed) {
  std::string error;
  const std::string text = Write("text.png", {'h', 'e', 'l', 'l', 'o'});
  EXPECT_FALSE(CheckImageBeforeDecoding(text, &error));
  EXPECT_EQ(error, text + ": not a PNG or JPEG image");
  std::vector<unsigned char> cut = PngHeader(10, 10);
  cut.resize(20);
  const std::string truncated = Write("cut.png", cut);
  EXPECT_FALSE(CheckImageBeforeDecoding(truncated, &error));
  EXPECT_EQ(error, truncated + ": damaged PNG header (no IHDR chunk first)");
  const std::string none = ::testing::TempDir() + "/no_such_image.png";
  EXPECT_FALSE(CheckImageBeforeDecoding(none, &error));
  EXPECT_EQ(error, none + ": No such file or directory");
}

}  // namespace
}  // namespace forager
