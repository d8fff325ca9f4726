#pragma once
// No input is trusted, no file is lost (SPEC 7, issue 11): inputs are read
// only when they are regular files of a bounded size, outputs are replaced
// whole or not at all, and no output may be one of the inputs.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mawpf {

// Inputs larger than this are refused (raise with `--max-input-mb`): a map is
// at most 16384 x 16384 cells (268 MB); result files of 10,000 agents over
// 1,000 steps are about 150 MB.
constexpr std::size_t kDefaultMaxInputMb = 512;

// The whole file. Refuses, with InputError (exit 2): a path that cannot be
// opened, anything but a regular file (FIFO, device, directory: opened with
// O_NONBLOCK and judged by fstat, so a FIFO without a writer never blocks),
// and a file of more than `max_bytes` (also one that grows while read).
std::string read_input_file(const std::string& path, std::size_t max_bytes = kDefaultMaxInputMb << 20);

// InputError when `output` names one of `inputs`: the same path (after
// normalisation) or, when both exist, the same device and inode (hard links,
// symbolic links, "./a" vs "a").
void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs);

// Writes `text` to a temporary file in the folder of `path` (same file
// system) and renames it onto `path`, so that `path` holds either the previous
// file or the whole new one, never a truncated one. No fsync: the rename is
// atomic for every reader; surviving a power cut would cost a disk flush per
// result, which the time limit cannot afford. On failure the temporary file
// is removed and InputError names the path and the system's reason.
void write_file_atomic(const std::string& path, std::string_view text);

// The writer used for each chunk, injectable for tests (a disk that fills
// up): returns the bytes written, or -1 with errno set, like ::write.
using ChunkWriter = std::function<long(int fd, const char* data, std::size_t size)>;
void write_file_atomic(const std::string& path, std::string_view text, const ChunkWriter& writer);

}  // namespace mawpf
