// The large-array allocator: small blocks aligned to a cache line, large ones to 2 MB (so that
// the kernel can back them with huge pages), and both usable as ordinary vectors through growth.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "anatomesh/core/large_buffer.h"

namespace anatomesh {
namespace {

TEST(LargeBuffer, LargeBlocksAreAlignedToHugePagesAndKeepTheirContentsThroughGrowth) {
  std::vector<std::uint32_t, LargeBufferAllocator<std::uint32_t>> values;
  for (std::uint32_t i = 0; i < 3'000'000; ++i) values.push_back(i);  // crosses 4 MB while growing
  ASSERT_EQ(values.size(), 3'000'000u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(values.data()) % (std::uintptr_t{2} << 20), 0u);
  std::uint64_t sum = std::accumulate(values.begin(), values.end(), std::uint64_t{0});
  EXPECT_EQ(sum, std::uint64_t{3'000'000} * 2'999'999 / 2);
  values.resize(10);
  values.shrink_to_fit();  // back to a small block, on a cache line
  EXPECT_EQ(values[9], 9u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(values.data()) % 64, 0u);
  std::vector<double, LargeBufferAllocator<double>> copy(values.begin(), values.end());
  EXPECT_EQ(copy.back(), 9.0);
}

}  // namespace
}  // namespace anatomesh
