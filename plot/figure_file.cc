#include "plot/figure_file.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "plot/svg_figure.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRendererMissing =
    "rsvg-convert not found: apt-get install librsvg2-bin (or plots.format: svg)";

// rsvg-convert rasterizing one SVG: started, then finished (its exit read, its log removed).
class Rasterizer {
 public:
  Rasterizer(std::string svg, std::string png, std::string log)
      : svg_(std::move(svg)), png_(std::move(png)), log_(std::move(log)) {
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
      }
      const char* argv[] = {"rsvg-convert", "-f", "png", "-o", png_.c_str(), svg_.c_str(),
                            nullptr};
      ::execvp(argv[0], const_cast<char* const*>(argv));
      ::_exit(errno == ENOENT ? 127 : 126);
    }
  }

  // Waits for it: empty when the PNG was written, else the error (the renderer missing, or
  // what it said). The SVG is removed once it is a PNG.
  std::string Finish() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    std::ifstream messages(log_);
    std::stringstream text;
    text << messages.rdbuf();
    std::error_code ignored;
    fs::remove(log_, ignored);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return kRendererMissing;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string said = text.str();
      while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
      return "rsvg-convert failed on " + svg_ + ": " + (said.empty() ? "no message" : said);
    }
    fs::remove(svg_, ignored);
    return "";
  }

 private:
  std::string svg_, png_, log_;
  pid_t pid_ = -1;
};

}  // namespace

std::vector<std::string> WriteFigures(const std::vector<Figure>& figures,
                                      const std::vector<std::string>& stems, PlotFormat format) {
  if (figures.size() != stems.size()) {
    throw std::invalid_argument("WriteFigures: one stem per figure");
  }
  // A PNG's drawing goes to a file of its own, so that an SVG already there (a run's, when
  // `dlc plot --format png` draws into its folder) is left as it was.
  const char* svg_suffix = format == PlotFormat::kSvg ? ".svg" : ".png.svg";
  std::vector<std::string> written;
  for (size_t i = 0; i < figures.size(); ++i) {
    written.push_back(stems[i] + svg_suffix);
    WriteSvgFigure(figures[i], written.back());
  }
  if (format == PlotFormat::kSvg) return written;
  // One renderer per core at a time: each is a process start and a font set-up.
  const size_t at_once = std::max(1u, std::thread::hardware_concurrency());
  std::deque<Rasterizer> running;
  std::vector<std::string> errors(figures.size());
  size_t finished = 0;
  try {
    for (size_t i = 0; i < figures.size(); ++i) {
      if (running.size() == at_once) {
        errors[finished++] = running.front().Finish();
        running.pop_front();
      }
      running.emplace_back(written[i], stems[i] + ".png", stems[i] + ".render.log");
      written[i] = stems[i] + ".png";
    }
  } catch (...) {  // a fork failed: leave no child behind
    for (; !running.empty(); running.pop_front()) running.front().Finish();
    throw;
  }
  for (; !running.empty(); running.pop_front()) errors[finished++] = running.front().Finish();
  for (const std::string& error : errors) {  // the first figure's error, whatever finished first
    if (!error.empty()) throw std::runtime_error(error);
  }
  return written;
}

}  // namespace dlc
