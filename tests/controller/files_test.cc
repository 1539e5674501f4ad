// SHA-256 against the FIPS 180-4 / NIST example vectors, and the one atomic writer
// (forager/atomic_file.h): complete file or old file, never a temporary file left.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "forager/atomic_file.h"
#include "forager/sha256.h"

namespace forager {
namespace {

TEST(Sha256Test, NistVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                      "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  // One million 'a', fed in uneven pieces (block boundaries inside Update).
  Sha256 s;
  const std::string piece(997, 'a');
  size_t left = 1000000;
  while (left > 0) {
    size_t n = std::min(left, piece.size());
    s.Update(piece.data(), n);
    left -= n;
  }
  EXPECT_EQ(s.Hex(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the padding boundary (55, 56, 64 bytes) agree with one-shot hashing.
  for (size_t n : {55u, 56u, 63u, 64u, 65u}) {
    std::string text(n, 'x');
    Sha256 piecewise;
    for (char c : text) piecewise.Update(&c, 1);
    EXPECT_EQ(piecewise.Hex(), Sha256Hex(text)) << n;
  }
  // 56 bytes: the length that needs a second padding block (value from Python's hashlib).
  EXPECT_EQ(Sha256Hex(std::string(56, 'x')),
            "04c26261370ee7541549d16dee320c723e3fd14671e66a099afe0a377c16888e");
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Sha256Test, FileHashAndUnreadableFile) {
  const std::string path = ::testing::TempDir() + "/sha256_file.txt";
  {
    std::ofstream f(path, std::ios::binary);
    f << "abc";
  }
  std::string hex, error;
  ASSERT_TRUE(Sha256File(path, &hex, &error)) << error;
  EXPECT_EQ(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_FALSE(Sha256File(path + ".missing", &hex, &error));
  EXPECT_NE(error.find(path + ".missing"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(AtomicFileTest, ReplacesTheFileAndLeavesNoTemporary) {
  const std::string path = ::testing::TempDir() + "/atomic_replace.json";
  std::string error;
  ASSERT_TRUE(WriteFileAtomic(path, "old\n", &error)) << error;
  ASSERT_TRUE(WriteFileAtomic(path, "new\n", &error)) << error;
  EXPECT_EQ(Slurp(path), "new\n");
  EXPECT_NE(access((path + ".tmp").c_str(), F_OK), 0);
  std::remove(path.c_str());
}

TEST(AtomicFileTest, WriteErrorKeepsTheOldFileAndRemovesTheTemporary) {
  // A real write error without root: a file size limit (RLIMIT_FSIZE) makes write() fail with
  // EFBIG past it, as a full disk makes it fail with ENOSPC; the same path in the writer.
  const std::string path = ::testing::TempDir() + "/atomic_full.json";
  std::string error;
  ASSERT_TRUE(WriteFileAtomic(path, "old\n", &error)) << error;
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &lim);
    std::string e;
    const bool ok = WriteFileAtomic(path, std::string(100000, 'x'), &e);
    // Exit 0 only when the write was refused with a message naming the file.
    _exit(!ok && e.find(path) != std::string::npos && e.find("too large") != std::string::npos
              ? 0
              : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the failed write was not reported";
  EXPECT_EQ(Slurp(path), "old\n");
  EXPECT_NE(access((path + ".tmp").c_str(), F_OK), 0) << "temporary file left behind";
  std::remove(path.c_str());
}

TEST(AtomicFileTest, UnwritableFolderIsReportedByPath) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomic("/nonexistent-dir/x.json", "x", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.json"), std::string::npos) << error;
}

}  // namespace
}  // namespace forager
