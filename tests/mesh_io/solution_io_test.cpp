// Medit .sol files: scalar and tensor round trips, the tensor entry order, and errors.
#include <gtest/gtest.h>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::TemporaryDirectory;

TEST(SolutionIo, ScalarRoundTripIsExact) {
  VertexSolution solution;
  solution.scalars = {0.1, 1.0 / 3.0, 2.5e-9, 1234.5678, -0.0};
  TemporaryDirectory folder;
  write_medit_solution(solution, folder / "size.sol");
  const VertexSolution read = read_medit_solution(folder / "size.sol");
  EXPECT_EQ(read.kind, VertexSolution::Kind::kScalar);
  EXPECT_EQ(read.size(), 5u);
  EXPECT_EQ(read.scalars, solution.scalars);
  const std::string text = testing::read_text_file(folder / "size.sol");
  EXPECT_NE(text.find("SolAtVertices\n5\n1 1\n"), std::string::npos) << text;
}

TEST(SolutionIo, TensorRoundTripUsesMeditOrder) {
  VertexSolution solution;
  solution.kind = VertexSolution::Kind::kTensor;
  solution.tensors = {SymmetricMatrix3{1, 2, 4, 3, 5, 6}, SymmetricMatrix3::isotropic(0.3)};
  TemporaryDirectory folder;
  write_medit_solution(solution, folder / "metric.sol");
  const std::string text = testing::read_text_file(folder / "metric.sol");
  // xx=1 xy=2 xz=4 yy=3 yz=5 zz=6 is listed m11 m12 m22 m13 m23 m33.
  EXPECT_NE(text.find("SolAtVertices\n2\n1 3\n1 2 3 4 5 6\n"), std::string::npos) << text;
  const VertexSolution read = read_medit_solution(folder / "metric.sol");
  EXPECT_EQ(read.kind, VertexSolution::Kind::kTensor);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read.tensors[0], solution.tensors[0]);
  EXPECT_EQ(read.tensors[1], solution.tensors[1]);
}

TEST(SolutionIo, ReadsMmgStyleFileWithComments) {
  TemporaryDirectory folder;
  testing::write_text_file(folder / "mmg.sol",
                           "MeshVersionFormatted 1\n\nDimension 3\n# written by hand\nSolAtVertices\n3\n1 1\n\n"
                           "0.5\n0.25\n1e-2\n\nEnd\n");
  const VertexSolution read = read_medit_solution(folder / "mmg.sol");
  EXPECT_EQ(read.scalars, (std::vector<double>{0.5, 0.25, 0.01}));
}

TEST(SolutionIo, ErrorsNameFileAndLine) {
  TemporaryDirectory folder;
  testing::write_text_file(folder / "bad.sol", "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n1 1\n0.5\nzero\nEnd\n");
  try {
    read_medit_solution(folder / "bad.sol");
    FAIL() << "no error";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("bad.sol"), std::string::npos) << message;
    EXPECT_NE(message.find("line 7"), std::string::npos) << message;
  }
  testing::write_text_file(folder / "vector.sol", "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n1\n1 2\n0 0 1\nEnd\n");
  EXPECT_THROW(read_medit_solution(folder / "vector.sol"), Error);
  EXPECT_THROW(write_medit_solution(VertexSolution{}, folder / "empty.sol"), Error);
  EXPECT_FALSE(std::filesystem::exists(folder / "empty.sol"));
}

}  // namespace
}  // namespace anatomesh
