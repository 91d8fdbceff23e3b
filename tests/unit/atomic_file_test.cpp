// Crash-safe writes (shared/include/robogan/atomic_file.hpp): what a user relies on when a run's
// checkpoint, table or model is saved, and when a killed job is resumed.
#include "robogan/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace robogan;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("atomic_file_test-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string contents(const fs::path& p) {
  std::string err;
  return read_file(p.string(), &err).value_or("<unreadable: " + err + ">");
}

int temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

TEST(AtomicFile, WriteReplacesTheFileWholeReadableByOthersAndLeavesNoTemporary) {
  const fs::path d = scratch("replace");
  const fs::path f = d / "checkpoint.bin";
  std::string err;
  ASSERT_TRUE(write_file_atomic(f.string(), "old", &err)) << err;
  ASSERT_TRUE(write_file_atomic(f.string(), std::string(100000, 'n'), &err)) << err;
  EXPECT_EQ(contents(f), std::string(100000, 'n'));
  EXPECT_EQ(temporaries(d), 0);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(AtomicFile, AFailedWriteNamesThePathAndLeavesNoTemporary) {
  const fs::path d = scratch("fail");
  std::string err;
  EXPECT_FALSE(write_file_atomic((d / "no-such-dir" / "t.csv").string(), "x", &err));
  EXPECT_NE(err.find("no-such-dir/t.csv"), std::string::npos) << err;
  // The target is a directory: refused before a temporary is made.
  fs::create_directories(d / "table.csv");
  err.clear();
  EXPECT_FALSE(write_file_atomic((d / "table.csv").string(), "x", &err));
  EXPECT_NE(err.find("table.csv: is a directory, not a file"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_directory(d / "table.csv"));
  EXPECT_EQ(temporaries(d), 0);
}

TEST(AtomicFile, AFileWrittenInPiecesAppearsOnlyWhenCommitted) {
  const fs::path d = scratch("pieces");
  const fs::path f = d / "log.txt";
  std::string err;
  ASSERT_TRUE(write_file_atomic(f.string(), "old log\n", &err)) << err;
  {
    AtomicFileWriter w;
    ASSERT_TRUE(w.open(f.string(), &err)) << err;
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(w.write("line " + std::to_string(i) + "\n", &err)) << err;
    EXPECT_EQ(contents(f), "old log\n");  // readers see the old file until the commit
    EXPECT_EQ(temporaries(d), 1);
    ASSERT_TRUE(w.commit(&err)) << err;
    EXPECT_FALSE(w.write("after\n", &err));  // a committed writer is done
  }
  EXPECT_EQ(contents(f), "line 0\nline 1\nline 2\n");
  EXPECT_EQ(temporaries(d), 0);
  {
    AtomicFileWriter w;  // abandoned, as when a command fails half way: the old file stays
    ASSERT_TRUE(w.open(f.string(), &err)) << err;
    ASSERT_TRUE(w.write("half", &err)) << err;
  }
  EXPECT_EQ(contents(f), "line 0\nline 1\nline 2\n");
  EXPECT_EQ(temporaries(d), 0);
  AtomicFileWriter missing;
  EXPECT_FALSE(missing.open((d / "no-such-dir" / "log.txt").string(), &err));
  EXPECT_NE(err.find("no-such-dir/log.txt: cannot create temporary file"), std::string::npos) << err;
}

TEST(AtomicFile, ADeviceOrPipeIsRefusedAndALinkKeepsPointingAtTheNewFile) {
  const fs::path d = scratch("special");
  std::string err;
  // As root, a rename over /dev/null would have made it a file for every process on the machine.
  EXPECT_FALSE(write_file_atomic("/dev/null", "x", &err));
  EXPECT_EQ(err, "/dev/null: is a character device, not a file; nothing written");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  ASSERT_EQ(::mkfifo((d / "pipe").c_str(), 0644), 0);
  EXPECT_FALSE(write_file_atomic((d / "pipe").string(), "x", &err));
  EXPECT_NE(err.find("pipe: is a named pipe"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_fifo(d / "pipe"));
  fs::create_directories(d / "table.csv");
  AtomicFileWriter w;
  EXPECT_FALSE(w.open((d / "table.csv").string(), &err));  // at once, not after a long write
  EXPECT_NE(err.find("table.csv: is a directory"), std::string::npos) << err;
  ASSERT_TRUE(write_file_atomic((d / "real.log").string(), "old", &err)) << err;
  fs::create_symlink("real.log", d / "link.log");
  ASSERT_TRUE(write_file_atomic((d / "link.log").string(), "new", &err)) << err;
  EXPECT_TRUE(fs::is_symlink(d / "link.log"));
  EXPECT_EQ(contents(d / "real.log"), "new");
  fs::create_symlink("made.log", d / "dangling.log");  // its file is made, the link kept
  ASSERT_TRUE(write_file_atomic((d / "dangling.log").string(), "made", &err)) << err;
  EXPECT_TRUE(fs::is_symlink(d / "dangling.log"));
  EXPECT_EQ(contents(d / "made.log"), "made");
  fs::create_symlink("loop-b", d / "loop-a");
  fs::create_symlink("loop-a", d / "loop-b");
  EXPECT_FALSE(write_file_atomic((d / "loop-a").string(), "x", &err));
  EXPECT_NE(err.find("loop-a: cannot write there: Too many levels of symbolic links"), std::string::npos) << err;
  EXPECT_EQ(temporaries(d), 0);
}

TEST(AtomicFile, SyncOfAnAppendedFileSucceedsAndAMissingOneIsNamed) {
  const fs::path d = scratch("sync");
  std::ofstream(d / "metrics.csv") << "iteration,loss\n1,0.5\n";
  std::string err;
  EXPECT_TRUE(sync_file((d / "metrics.csv").string(), &err)) << err;
  EXPECT_FALSE(sync_file((d / "gone.csv").string(), &err));
  EXPECT_NE(err.find("gone.csv: fsync failed"), std::string::npos) << err;
}

TEST(AtomicFile, ResumeRemovesOnlyTheTemporariesOfInterruptedWrites) {
  const fs::path d = scratch("remove");
  for (const char* name : {"checkpoint.bin.tmp.AbC123", "runs.json.tmp.x1Y2z3", "checkpoint.bin", "notes.tmp.txt", "a.tmp.AbC12"})
    std::ofstream(d / name) << "x";
  fs::create_directories(d / "sub");
  std::ofstream(d / "sub" / "b.tmp.AbC123") << "x";
  remove_interrupted_writes(d.string());
  EXPECT_FALSE(fs::exists(d / "checkpoint.bin.tmp.AbC123"));
  EXPECT_FALSE(fs::exists(d / "runs.json.tmp.x1Y2z3"));
  for (const char* kept : {"checkpoint.bin", "notes.tmp.txt", "a.tmp.AbC12", "sub/b.tmp.AbC123"}) EXPECT_TRUE(fs::exists(d / kept)) << kept;
}

TEST(AtomicFile, APrefixKeepsToTheTemporariesOfThoseFiles) {
  const fs::path d = scratch("prefix");
  for (const char* name : {"model-000003.rgm.tmp.AbC123", "notes.txt.tmp.AbC123"}) std::ofstream(d / name) << "x";
  remove_interrupted_writes(d.string(), std::chrono::seconds(0), "model-");
  EXPECT_FALSE(fs::exists(d / "model-000003.rgm.tmp.AbC123"));
  EXPECT_TRUE(fs::exists(d / "notes.txt.tmp.AbC123"));
}

TEST(AtomicFile, InASharedDirectoryOnlyOldTemporariesAreRemoved) {
  const fs::path d = scratch("shared");
  std::ofstream(d / "old.csv.tmp.AbC123") << "x";
  std::ofstream(d / "fresh.csv.tmp.XyZ789") << "x";  // another process's write in progress
  fs::last_write_time(d / "old.csv.tmp.AbC123", fs::file_time_type::clock::now() - std::chrono::hours(2));
  remove_interrupted_writes(d.string(), std::chrono::hours(1));
  EXPECT_FALSE(fs::exists(d / "old.csv.tmp.AbC123"));
  EXPECT_TRUE(fs::exists(d / "fresh.csv.tmp.XyZ789"));
}

TEST(AtomicFile, LinesAreReadNoFurtherThanTheLimit) {
  std::istringstream in("ab\n\n" + std::string(100, 'x') + "\nlast");
  std::string line;
  ASSERT_TRUE(read_line_at_most(in, 8, &line));
  EXPECT_EQ(line, "ab");
  ASSERT_TRUE(read_line_at_most(in, 8, &line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(read_line_at_most(in, 8, &line));
  EXPECT_EQ(line.size(), 9u);  // stopped one past the limit: the caller refuses the line
  std::istringstream end("last");
  ASSERT_TRUE(read_line_at_most(end, 8, &line));
  EXPECT_EQ(line, "last");  // a last line without its newline
  EXPECT_FALSE(read_line_at_most(end, 8, &line));
}

}  // namespace
