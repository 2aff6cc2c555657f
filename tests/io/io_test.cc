// Files written whole or not at all, journals that keep their rows through
// a kill, and output folders checked before anything is written.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/captured_stderr.h"
#include "io/journal.h"
#include "io/output_dir.h"

namespace mearm::io {
namespace {

namespace fs = std::filesystem;

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/io_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Entries(const std::string& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// Runs `body` in a child whose files may not grow past `bytes` (writes past
// it fail with EFBIG, as a full disk's fail with ENOSPC); its exit status.
template <class Body>
int WithFileSizeLimit(rlim_t bytes, Body body) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    _exit(body());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST(AtomicFile, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const std::string dir = Fresh("replace"), path = dir + "/a.txt";
  WriteFileAtomically(path, "old\n");
  WriteFileAtomically(path, "new\n");
  EXPECT_EQ(Read(path), "new\n");
  EXPECT_EQ(Entries(dir), 1);
}

TEST(AtomicFile, AFullDiskThrowsNamingTheFileAndKeepsTheOldOne) {
  const std::string dir = Fresh("full"), path = dir + "/a.txt";
  WriteFileAtomically(path, "old\n");
  const int code = WithFileSizeLimit(1024, [&] {
    try {
      WriteFileAtomically(path, std::string(4096, 'x'));
    } catch (const WriteError& e) {
      const std::string what = e.what();
      return what.find(path) != std::string::npos && what.find("cannot write it") != std::string::npos ? 0 : 1;
    }
    return 2;
  });
  EXPECT_EQ(code, 0);
  EXPECT_EQ(Read(path), "old\n");
  EXPECT_EQ(Entries(dir), 1);  // the temporary is gone
}

TEST(AtomicFile, AFolderThatIsNotThereIsAWriteError) {
  EXPECT_THROW(WriteFileAtomically(::testing::TempDir() + "/no/such/folder/a.txt", "x"), WriteError);
}

TEST(AtomicFile, ATemporaryBesideIsRemovedUnlessCommitted) {
  const std::string dir = Fresh("beside"), path = dir + "/v.mp4";
  {
    TempBeside t(path);
    EXPECT_EQ(fs::path(t.temp_path()).extension(), ".mp4");
    std::ofstream(t.temp_path()) << "frames";
  }
  EXPECT_EQ(Entries(dir), 0);
  TempBeside t(path);
  std::ofstream(t.temp_path()) << "frames";
  t.Commit();
  EXPECT_EQ(Read(path), "frames");
  EXPECT_EQ(Entries(dir), 1);
}

TEST(Journal, RowsAreInThePartialFileAsTheyComeAndRenamedAtTheEnd) {
  const std::string dir = Fresh("journal"), path = dir + "/routes.csv";
  WriteFileAtomically(path, "an earlier result\n");
  Journal j(path, "h\n");
  j.Append("1\n");
  EXPECT_EQ(Read(PartialPath(path)), "h\n1\n");
  EXPECT_EQ(Read(path), "an earlier result\n");
  j.Append("2\n3\n");
  j.Commit();
  EXPECT_EQ(Read(path), "h\n1\n2\n3\n");
  EXPECT_FALSE(fs::exists(PartialPath(path)));
}

TEST(Journal, AKilledWriterKeepsEveryRowItAppended) {
  const std::string dir = Fresh("killed"), path = dir + "/rows.csv";
  const pid_t pid = fork();
  if (pid == 0) {
    Journal j(path, "h\n");
    for (int i = 0; i < 100; ++i) j.Append(std::to_string(i) + "\n");
    kill(getpid(), SIGKILL);
  }
  waitpid(pid, nullptr, 0);
  const WholeLines lines = ReadWholeLines(PartialPath(path));
  ASSERT_EQ(lines.lines.size(), 101u);
  EXPECT_EQ(lines.lines.back(), "99");
  EXPECT_FALSE(lines.torn);
  EXPECT_FALSE(fs::exists(path));
}

TEST(Journal, AFullDiskOnAppendThrowsNamingThePartialFile) {
  const std::string dir = Fresh("journal_full"), path = dir + "/rows.csv";
  const int code = WithFileSizeLimit(2048, [&] {
    Journal j(path, "h\n");
    try {
      for (int i = 0; i < 1000; ++i) j.Append(std::string(63, 'r') + "\n");
    } catch (const WriteError& e) {
      return std::string(e.what()).find(PartialPath(path)) != std::string::npos ? 0 : 1;
    }
    return 2;
  });
  EXPECT_EQ(code, 0);
}

TEST(WholeLines, ATornLastLineIsDroppedAndSaid) {
  const std::string dir = Fresh("torn"), path = dir + "/t.csv";
  std::ofstream(path) << "a\nb\nc,tor";
  const WholeLines lines = ReadWholeLines(path);
  EXPECT_EQ(lines.lines, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(lines.torn);
  EXPECT_THROW(ReadWholeLines(dir + "/missing.csv"), std::runtime_error);
}

TEST(OutputDir, NewEmptyOrOwnFoldersAreTakenOthersRefused) {
  const std::string dir = Fresh("claim");
  const OutputDirRules rules{.option = "sort: --out", .own_names = {"routes.csv", "*.mp4"}};
  EXPECT_NO_THROW(CheckOutputDir(dir + "/new/deeper", rules));
  EXPECT_NO_THROW(CheckOutputDir(dir, rules));
  // A campaign killed while its journal was rewritten leaves
  // .routes.csv.partial.tmp-PID: --resume takes the folder (Faults.*).
  for (const char* own : {"routes.csv", "routes.csv.partial", ".routes.csv.tmp-12", ".routes.csv.partial.tmp-7",
                          "trial.mp4", ".trial.tmp-3.mp4"}) {
    std::ofstream(dir + "/" + own) << "x";
  }
  EXPECT_NO_THROW(CheckOutputDir(dir, rules));
  std::ofstream(dir + "/notes.txt") << "mine";
  try {
    CheckOutputDir(dir, rules);
    ADD_FAILURE() << "a folder with a user's file was taken";
  } catch (const OutputDirRefused& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  OutputDirRules forced = rules;
  forced.force = true;
  EXPECT_NO_THROW(CheckOutputDir(dir, forced));
  EXPECT_THROW(CheckOutputDir(dir + "/notes.txt", forced), OutputDirRefused);  // a file, not a folder
  EXPECT_THROW(CheckOutputDir(dir + "/notes.txt/below", forced), OutputDirRefused);
  EXPECT_THROW(CheckOutputDir("", rules), OutputDirRefused);
}

TEST(OutputDir, AFileThatCannotBeCreatedIsRefused) {
  const std::string dir = Fresh("file");
  EXPECT_NO_THROW(CheckWritableFile(dir + "/v.mp4", "sort: --video"));
  EXPECT_THROW(CheckWritableFile(dir, "sort: --video"), OutputDirRefused);
  std::ofstream(dir + "/plain") << "x";
  EXPECT_THROW(CheckWritableFile(dir + "/plain/v.mp4", "sort: --video"), OutputDirRefused);
  EXPECT_THROW(CheckWritableFile(dir + "/not/yet/v.mp4", "render: --out"), OutputDirRefused);
  EXPECT_NO_THROW(CheckWritableFile(dir + "/not/yet/v.mp4", "sort: --video", true));  // made when written
}

// A library's lines on stderr are held for our message, and fd 2 comes back.
TEST(CapturedStderr, HoldsWhatIsWrittenToFd2AndRestoresIt) {
  const int before = ::dup(STDERR_FILENO);
  {
    const CapturedStderr quiet;
    EXPECT_EQ(quiet.InParentheses(), "");
    std::fprintf(stderr, "libpng error: bad adaptive filter value\nsecond line\n");
    (void)!::write(STDERR_FILENO, "raw\n", 4);
    EXPECT_EQ(quiet.FirstLine(), "libpng error: bad adaptive filter value");
    EXPECT_EQ(quiet.InParentheses(), " (libpng error: bad adaptive filter value)");
  }
  {
    const CapturedStderr quiet;
    std::fprintf(stderr, "%s\n", std::string(400, 'x').c_str());
    EXPECT_EQ(quiet.FirstLine().size(), 160u);
  }
  struct stat now {}, then {};
  ASSERT_EQ(::fstat(STDERR_FILENO, &now), 0);
  ASSERT_EQ(::fstat(before, &then), 0);
  EXPECT_EQ(now.st_ino, then.st_ino);  // fd 2 is the terminal (or log) it was
  EXPECT_EQ(now.st_dev, then.st_dev);
  ::close(before);
}

}  // namespace
}  // namespace mearm::io
