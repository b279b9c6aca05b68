// Video: the frames encoded into an MP4 by an ffmpeg found on PATH (posix_spawn, its stderr read back for the
// error message).
#include "walkrun/sim/render.h"

#include "walkrun/core/scenario.h"  // format_number

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "render_internal.h"
#include "walkrun/core/format.h"

extern char** environ;  // POSIX: the process environment, passed on to ffmpeg

namespace walkrun {

using render_internal::positive_finite;

namespace {

// Shortest round-trip form independent of the C locale (for ffmpeg's command line; messages use format_number).
std::string c_locale_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The first executable regular file named `ffmpeg` in a PATH directory (an empty entry is the working directory,
// as for execvp); empty if none or PATH is unset.
std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string_view rest = path;
  while (true) {
    const std::size_t colon = rest.find(':');
    std::string dir(rest.substr(0, colon));
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/ffmpeg";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (colon == std::string_view::npos) return {};
    rest.remove_prefix(colon + 1);
  }
}

}  // namespace

bool encode_mp4(const std::string& frame_pattern, double fps, const std::filesystem::path& out) {
  if (!positive_finite(fps))
    throw std::invalid_argument("encode_mp4: expected a positive finite fps, got " + format_number(fps));
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) return false;

  // An output name starting with '-' would read as an option.
  const std::string out_arg = out.is_relative() && out.string().starts_with('-') ? "./" + out.string() : out.string();
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-framerate", c_locale_number(fps), "-i", frame_pattern,
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                                   // x264's veryfast preset: half the CPU time of its default (medium) on the
                                   // thesis animation, and a file 8 % smaller (flat-shaded frames), measured
                                   "-c:v", "libx264", "-preset", "veryfast", "-f", "mp4", out_arg};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string what = "encode_mp4: ffmpeg encoding '" + frame_pattern + "' into '" + out.string() + "'";
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw std::runtime_error(what + ": cannot create a pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);  // stderr into the pipe (dup2 clears O_CLOEXEC)
  pid_t pid = 0;
  const int spawn_rc = ::posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (spawn_rc != 0) {
    ::close(pipe_fd[0]);
    throw std::runtime_error(what + ": cannot start " + ffmpeg + ": " + std::strerror(spawn_rc));
  }
  std::string errors;  // ffmpeg's stderr, read to its end so that ffmpeg never blocks on a full pipe
  char chunk[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], chunk, sizeof chunk);
    if (n > 0) errors.append(chunk, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(what + ": waitpid failed: " + std::strerror(errno));
  constexpr std::size_t kKeep = 2000;  // the end of a long error output is the informative part
  if (errors.size() > kKeep) errors = "…" + errors.substr(errors.size() - kKeep);
  while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) errors.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error(what + " failed (" + how + ")" + (errors.empty() ? "" : ": " + errors));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(out, ec) || std::filesystem::file_size(out, ec) == 0)
    throw std::runtime_error(what + ": ffmpeg succeeded but wrote no file" + (errors.empty() ? "" : ": " + errors));
  return true;
}

}  // namespace walkrun
