// The bad-blob corpus (tests/data/bad-blob/, written by its make_corpus.py from a baked walk
// cycle): every file is refused by Sampler::load with the reason expected.txt gives it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <animcurve/runtime/sampler.hpp>

namespace animcurve {
namespace {

const std::filesystem::path kCorpus = ANIMCURVE_SOURCE_DIR "/tests/data/bad-blob";

std::vector<std::byte> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto b = std::as_bytes(std::span<const char>(c));
  return {b.begin(), b.end()};
}

TEST(BadBlobCorpus, EveryFileIsRefusedWithItsReason) {
  std::ifstream listing(kCorpus / "expected.txt");
  ASSERT_TRUE(listing) << "no expected.txt";
  std::string line;
  std::size_t checked = 0;
  while (std::getline(listing, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string name = line.substr(0, tab), reason = line.substr(tab + 1);
    SCOPED_TRACE(name);
    ASSERT_TRUE(std::filesystem::exists(kCorpus / name));
    try {
      (void)Sampler::load(read_bytes(kCorpus / name));
      ADD_FAILURE() << "loaded";
    } catch (const SamplerBlobError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
    ++checked;
  }
  // Every .acb of the folder is listed.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(kCorpus)) {
    files += e.path().extension() == ".acb" ? 1 : 0;
  }
  EXPECT_EQ(files, checked);
  EXPECT_GE(checked, 15u);
}

}  // namespace
}  // namespace animcurve
