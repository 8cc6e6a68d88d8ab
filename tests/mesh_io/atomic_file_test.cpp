// write_file_atomically: success renames into place; a throwing writer leaves no trace and
// keeps an existing target intact; the real writers go through it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::TemporaryDirectory;

std::size_t file_count(const std::filesystem::path& folder) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    (void)entry;
    ++count;
  }
  return count;
}

TEST(AtomicFile, WritesBesideTheTargetThenRenames) {
  TemporaryDirectory folder;
  const auto target = folder / "out.txt";
  std::filesystem::path used;
  write_file_atomically(target, [&](const std::filesystem::path& temporary) {
    used = temporary;
    EXPECT_EQ(temporary.parent_path(), folder.path());
    EXPECT_NE(temporary, target);
    EXPECT_FALSE(std::filesystem::exists(target));
    testing::write_text_file(temporary, "done");
  });
  EXPECT_EQ(testing::read_text_file(target), "done");
  EXPECT_FALSE(std::filesystem::exists(used));
  EXPECT_EQ(file_count(folder.path()), 1u);
}

TEST(AtomicFile, ThrowingWriterLeavesNoTargetAndNoTemporary) {
  TemporaryDirectory folder;
  const auto target = folder / "out.txt";
  EXPECT_THROW(write_file_atomically(target,
                                     [](const std::filesystem::path& temporary) {
                                       testing::write_text_file(temporary, "half");
                                       throw std::runtime_error("disk on fire");
                                     }),
               std::runtime_error);
  EXPECT_EQ(file_count(folder.path()), 0u);
}

TEST(AtomicFile, ThrowingWriterKeepsExistingTarget) {
  TemporaryDirectory folder;
  const auto target = folder / "out.txt";
  testing::write_text_file(target, "precious");
  EXPECT_THROW(write_file_atomically(target,
                                     [](const std::filesystem::path& temporary) {
                                       testing::write_text_file(temporary, "half");
                                       throw Error("writer failed");
                                     }),
               Error);
  EXPECT_EQ(testing::read_text_file(target), "precious");
  EXPECT_EQ(file_count(folder.path()), 1u);
}

TEST(AtomicFile, ReplacesExistingTargetOnSuccess) {
  TemporaryDirectory folder;
  const auto target = folder / "cube.stl";
  testing::write_text_file(target, "old");
  write_surface(testing::make_cube(), target);
  EXPECT_EQ(std::filesystem::file_size(target), 84u + 12u * 50u);
  EXPECT_EQ(file_count(folder.path()), 1u);
}

TEST(AtomicFile, MissingFolderIsAnError) {
  TemporaryDirectory folder;
  const auto target = folder / "no" / "such" / "cube.ply";
  try {
    write_surface(testing::make_cube(), target);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("cube.ply"), std::string::npos) << error.what();
  }
}

// What the CLI's SIGINT / SIGTERM handler calls: the temporary of a write under way is removed
// (and no longer once the write is over: the finished file stays).
TEST(AtomicFile, UnfinishedTemporariesAreRemovedOnRequest) {
  TemporaryDirectory folder;
  const auto target = folder / "out.txt";
  std::filesystem::path seen;
  EXPECT_THROW(write_file_atomically(target,
                                     [&](const std::filesystem::path& temporary) {
                                       testing::write_text_file(temporary, "half");
                                       seen = temporary;
                                       ASSERT_TRUE(std::filesystem::exists(temporary));
                                       remove_unfinished_temporaries();  // as if the signal came now
                                       EXPECT_FALSE(std::filesystem::exists(temporary));
                                     }),
               Error);  // the writer's file is gone: "the writer produced no file"
  EXPECT_FALSE(seen.empty());
  EXPECT_EQ(file_count(folder.path()), 0u);
  write_file_atomically(target, [&](const std::filesystem::path& temporary) { testing::write_text_file(temporary, "whole"); });
  remove_unfinished_temporaries();
  EXPECT_EQ(testing::read_text_file(target), "whole");
}

}  // namespace
}  // namespace anatomesh
