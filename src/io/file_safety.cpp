#include "mawpf/io/file_safety.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include "mawpf/util/error.hpp"

namespace mawpf {

namespace {

// Closes the descriptor on every path out of a function.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

std::string reason() { return std::strerror(errno); }

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string too_large(std::size_t max_bytes) {
  return "larger than " + std::to_string(max_bytes >> 20) + " MB (raise the bound with --max-input-mb)";
}

}  // namespace

std::string read_input_file(const std::string& path, std::size_t max_bytes) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(path, 0, "cannot open file: " + reason());
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw InputError(path, 0, "cannot read file: " + reason());
  if (!S_ISREG(st.st_mode)) throw InputError(path, 0, std::string("is ") + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes) throw InputError(path, 0, too_large(max_bytes));
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd.get(), buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path, 0, "cannot read file: " + reason());
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes) throw InputError(path, 0, too_large(max_bytes));
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out_norm = fs::weakly_canonical(fs::absolute(output, ec), ec);
  struct stat out_st {};
  const bool out_exists = ::stat(output.c_str(), &out_st) == 0;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    std::error_code ec2;
    const fs::path in_norm = fs::weakly_canonical(fs::absolute(input, ec2), ec2);
    struct stat in_st {};
    const bool same_inode = out_exists && ::stat(input.c_str(), &in_st) == 0 && in_st.st_dev == out_st.st_dev &&
                            in_st.st_ino == out_st.st_ino;
    if (output == input || (!ec && !ec2 && out_norm == in_norm) || same_inode) {
      throw InputError(output, 0, "refusing to write the output over the input " + input);
    }
  }
}

void write_file_atomic(const std::string& path, std::string_view text) {
  write_file_atomic(path, text, [](int fd, const char* data, std::size_t size) {
    return static_cast<long>(::write(fd, data, size));
  });
}

void write_file_atomic(const std::string& path, std::string_view text, const ChunkWriter& writer) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string temp = (folder / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  Fd fd(::mkstemp(temp.data()));
  if (fd.get() < 0) throw InputError(path, 0, "cannot write (temporary file in " + folder.string() + "): " + reason());
  auto fail = [&](const std::string& what) {
    const std::string why = reason();
    ::close(fd.release());
    ::unlink(temp.c_str());
    throw InputError(path, 0, what + ": " + why + " (the previous file, if any, is unchanged)");
  };
  // mkstemp makes the file 0600; a result file is as readable as any other file the user writes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd.get(), 0666 & ~mask) != 0) fail("cannot write");
  std::size_t done = 0;
  while (done < text.size()) {
    const long wrote = writer(fd.get(), text.data() + done, std::min<std::size_t>(text.size() - done, 1 << 20));
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) {
      if (wrote == 0) errno = ENOSPC;
      fail("write failed");
    }
    done += static_cast<std::size_t>(wrote);
  }
  if (::close(fd.release()) != 0) {
    const std::string why = reason();
    ::unlink(temp.c_str());
    throw InputError(path, 0, "write failed: " + why + " (the previous file, if any, is unchanged)");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(temp.c_str());
    throw InputError(path, 0, "cannot replace the file: " + why + " (the previous file, if any, is unchanged)");
  }
}

}  // namespace mawpf
