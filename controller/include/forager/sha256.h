// SHA-256 (FIPS 180-4) of bytes and of files, as lower-case hex: what run.json records of every
// file a run reads (scene, included MJCF, parameters, operator file, controller library), so a
// result names exactly what made it. Small and dependency-free; tested against the NIST vectors.
#ifndef FORAGER_SHA256_H_
#define FORAGER_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace forager {

// Incremental SHA-256: Update() any number of times, then Hex() (once).
class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  void Update(const std::string& bytes) { Update(bytes.data(), bytes.size()); }
  // The digest as 64 lower-case hex digits. Ends the computation.
  std::string Hex();

 private:
  void Block(const uint8_t* p);
  std::array<uint32_t, 8> h_;
  std::array<uint8_t, 64> buf_{};
  size_t buf_len_ = 0;
  uint64_t total_ = 0;  // bytes
};

// SHA-256 of `bytes`, hex.
std::string Sha256Hex(const std::string& bytes);

// SHA-256 of the file at `path`, hex. Returns false with a message naming the path when it
// cannot be read.
bool Sha256File(const std::string& path, std::string* hex, std::string* error);

}  // namespace forager

#endif  // FORAGER_SHA256_H_
