// No input is trusted, no file is lost (issue 11): bounded regular inputs,
// outputs never over inputs, atomic replacement even when the disk fills up.
#include "mawpf/io/file_safety.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "mawpf/util/error.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::run_cli;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FileSafety, ReadsARegularFileWhole) {
  testing::TempDir dir;
  const std::string text(100'000, 'x');
  EXPECT_EQ(read_input_file(dir.file("a", text)), text);
}

TEST(FileSafety, RefusesDirectoriesDevicesAndFifosWithoutBlocking) {
  testing::TempDir dir;
  EXPECT_NE(error_of([&] { read_input_file(dir.path("")); }).find("directory"), std::string::npos);
  EXPECT_NE(error_of([] { read_input_file("/dev/zero"); }).find("device"), std::string::npos);
  const std::string fifo = dir.path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO without a writer: opening it for reading blocked forever before.
  EXPECT_NE(error_of([&] { read_input_file(fifo); }).find("FIFO"), std::string::npos);
}

TEST(FileSafety, RefusesFilesOverTheBound) {
  testing::TempDir dir;
  const std::string path = dir.file("big", std::string((1 << 20) + 1, '.'));
  EXPECT_NE(error_of([&] { read_input_file(path, 1 << 20); }).find("--max-input-mb"), std::string::npos);
  EXPECT_EQ(read_input_file(path, 2 << 20).size(), (1u << 20) + 1);
}

TEST(FileSafety, OutputOverAnInputIsRefusedBySameNameOrSameInode) {
  testing::TempDir dir;
  const std::string input = dir.file("in.map", "x");
  const std::string link = dir.path("link.map");
  ASSERT_EQ(::link(input.c_str(), link.c_str()), 0);
  const std::string symlink = dir.path("sym.map");
  ASSERT_EQ(::symlink(input.c_str(), symlink.c_str()), 0);
  for (const std::string& out : {input, link, symlink, dir.path("./in.map"), dir.path("sub/../in.map")}) {
    EXPECT_NE(error_of([&] { refuse_output_over_input(out, {"other", input}); }).find("refusing"), std::string::npos)
        << out;
  }
  EXPECT_EQ(error_of([&] { refuse_output_over_input(dir.path("new.txt"), {input}); }), "");
}

TEST(FileSafety, AtomicWriteReplacesWholeOrLeavesThePreviousFile) {
  testing::TempDir dir;
  const std::string path = dir.file("result.txt", "previous\n");
  write_file_atomic(path, "new text\n");
  EXPECT_EQ(read_file_text(path), "new text\n");
  // A disk that fills up after 10 bytes (the injected writer).
  const std::string big(1 << 21, 'r');
  long budget = 10;
  const ChunkWriter full_disk = [&](int fd, const char* data, std::size_t size) -> long {
    if (budget <= 0) {
      errno = ENOSPC;
      return -1;
    }
    const long n = static_cast<long>(::write(fd, data, std::min<std::size_t>(size, static_cast<std::size_t>(budget))));
    budget -= n;
    return n;
  };
  const std::string message = error_of([&] { write_file_atomic(path, big, full_disk); });
  EXPECT_NE(message.find("No space left"), std::string::npos) << message;
  EXPECT_EQ(read_file_text(path), "new text\n");
  // No temporary file is left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path(""))) ++files;
  EXPECT_EQ(files, 1);
}

TEST(FileSafety, AtomicWriteKeepsTheUsualPermissions) {
  testing::TempDir dir;
  const std::string path = dir.path("fresh.txt");
  write_file_atomic(path, "x");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
}

const char* kMap = "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n";
const std::string kScen =
    "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";

// Finding of issue 11: solve/gen/view/export -o INPUT overwrote the input.
TEST(FileSafety, NoCommandWritesOverItsInput) {
  testing::TempDir dir;
  const std::string map = dir.file("m.map", kMap), scen = dir.file("a.scen", kScen);
  const std::string result = dir.path("r.txt");
  ASSERT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", result}).code, 0);
  const std::string result_text = read_file_text(result);
  const std::vector<std::vector<std::string>> commands = {
      {"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", map},
      {"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", dir.path("./a.scen")},
      {"gen", "-m", map, "-N", "2", "-o", map},
      {"view", "-m", map, result, "-o", result},
      {"export", "--format", "json", "-m", map, result, "-o", map},
  };
  for (const auto& args : commands) {
    const testing::CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_NE(r.err.find("refusing to write the output over the input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_file_text(map), kMap);
  EXPECT_EQ(read_file_text(scen), kScen);
  EXPECT_EQ(read_file_text(result), result_text);
}

TEST(FileSafety, CommandsRefuseNonRegularAndOversizedInputs) {
  testing::TempDir dir;
  const std::string scen = dir.file("a.scen", kScen);
  const testing::CliRun dev = run_cli({"validate", "-m", "/dev/zero", dir.file("r", "x")});
  EXPECT_EQ(dev.code, 2);
  EXPECT_NE(dev.err.find("/dev/zero: is a device"), std::string::npos) << dev.err;
  std::string rows;
  for (int y = 0; y < 1100; ++y) rows += std::string(1000, '.') + "\n";
  const std::string big = dir.file("big.map", "type octile\nheight 1100\nwidth 1000\nmap\n" + rows);
  const testing::CliRun over = run_cli({"gen", "-m", big, "-N", "2", "--max-input-mb", "1", "-o", dir.path("s")});
  EXPECT_EQ(over.code, 2);
  EXPECT_NE(over.err.find("larger than 1 MB"), std::string::npos) << over.err;
  EXPECT_EQ(run_cli({"gen", "-m", big, "-N", "2", "--max-input-mb", "2", "-o", dir.path("s")}).code, 0);
}

// The task file of lifelong, validate --tasks and view --tasks goes through the
// same bounded reader (a FIFO without a writer blocked `lifelong` before).
TEST(FileSafety, TaskFilesAreBoundedRegularFiles) {
  testing::TempDir dir;
  const std::string map = dir.file("m.map", kMap), scen = dir.file("a.scen", kScen);
  const std::string fifo = dir.path("t.tasks");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string result = dir.path("r.txt");
  const testing::CliRun r =
      run_cli({"lifelong", "-m", map, "-i", scen, "-N", "2", "--tasks", fifo, "--steps", "3", "-o", result});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("t.tasks: is a FIFO"), std::string::npos) << r.err;
  std::string lines = "tasks 1\n";
  while (lines.size() <= (1u << 20)) lines += "5 0\n0 0\n";
  const std::string big = dir.file("big.tasks", lines);
  const testing::CliRun over = run_cli({"lifelong", "-m", map, "-i", scen, "-N", "2", "--tasks", big, "--steps", "3",
                                        "--max-input-mb", "1", "-o", result});
  EXPECT_EQ(over.code, 2);
  EXPECT_NE(over.err.find("larger than 1 MB"), std::string::npos) << over.err;
  ASSERT_EQ(run_cli({"lifelong", "-m", map, "-i", scen, "-N", "2", "--tasks", big, "--steps", "3", "-o", result}).code, 0);
  const std::vector<std::vector<std::string>> readers = {
      {"validate", "-m", map, result, "-i", scen, "--tasks", fifo},
      {"view", "-m", map, result, "--tasks", fifo, "-o", dir.path("p.html")}};
  for (const auto& args : readers) {
    const testing::CliRun check = run_cli(args);
    EXPECT_EQ(check.code, 2) << args[0];
    EXPECT_NE(check.err.find("t.tasks: is a FIFO"), std::string::npos) << args[0] << ": " << check.err;
  }
}

// Finding of issue 11: on a full disk the previous result was replaced by a
// truncated file that said solved=1. The real binary with a file-size limit
// (RLIMIT_FSIZE, SIGXFSZ ignored, so writes fail with EFBIG) must leave it.
TEST(FileSafety, AFailedResultWriteLeavesThePreviousResult) {
  testing::TempDir dir;
  const std::string map = dir.file("m.map", kMap), scen = dir.file("a.scen", kScen);
  const std::string previous = "agents=0\nprevious result\n";
  const std::string result = dir.file("r.txt", previous);
  const std::string command = "bash -c \"trap '' XFSZ; ulimit -f 1; exec '" + std::string(MAWPF_BINARY) +
                              "' solve -m '" + map + "' -i '" + scen + "' -N 2 --solver pp --horizon 1 -o '" +
                              result + "' 2>'" + dir.path("err") + "'\"";
  // --horizon does not apply to pp: first a run that fails before writing.
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_EQ(read_file_text(result), previous);
  // A plan of more than 1 KB (ulimit -f 1 is 1,024 bytes) on a wider map.
  std::string rows;
  for (int y = 0; y < 12; ++y) rows += std::string(40, '.') + "\n";
  const std::string wide = dir.file("w.map", "type octile\nheight 12\nwidth 40\nmap\n" + rows);
  std::string wide_scen = "version 1\n";
  for (int i = 0; i < 10; ++i) {
    wide_scen += "0\tw.map\t40\t12\t0\t" + std::to_string(i) + "\t39\t" + std::to_string(i) + "\t0\t0\t0\n";
  }
  const std::string ws = dir.file("w.scen", wide_scen);
  const std::string big_command = "bash -c \"trap '' XFSZ; ulimit -f 1; exec '" + std::string(MAWPF_BINARY) +
                                  "' solve -m '" + wide + "' -i '" + ws + "' -N 10 --solver pp -o '" + result +
                                  "' 2>'" + dir.path("err") + "'\"";
  const int status = std::system(big_command.c_str());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(read_file_text(result), previous);
  EXPECT_NE(read_file_text(dir.path("err")).find("File too large"), std::string::npos) << read_file_text(dir.path("err"));
  // Without the limit the same command writes the whole result.
  EXPECT_EQ(run_cli({"solve", "-m", wide, "-i", ws, "-N", "10", "--solver", "pp", "-o", result}).code, 0);
  EXPECT_GT(read_file_text(result).size(), 1024u);
}

}  // namespace
}  // namespace mawpf
