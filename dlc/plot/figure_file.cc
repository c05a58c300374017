#include "dlc/plot/figure_file.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

#include "dlc/plot/svg_figure.h"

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

// Whether `program` is an executable file in a folder of PATH, as execvp would find it.
bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string_view folders = path ? path : "";
  while (true) {
    const size_t colon = folders.find(':');
    const std::string folder(folders.substr(0, colon));
    const std::string candidate = (folder.empty() ? std::string(".") : folder) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return true;
    if (colon == std::string_view::npos) return false;
    folders.remove_prefix(colon + 1);
  }
}

// The bytes rsvg-convert wrote to `path`.
std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read the rendered PNG");
  return bytes.str();
}

// Removes the files of `paths` (PNG drawings never left behind when rendering failed).
void RemoveAll(const std::vector<std::string>& paths) {
  std::error_code ignored;
  for (const std::string& path : paths) fs::remove(path, ignored);
}

}  // namespace

void RequirePlotRenderer(PlotFormat format) {
  if (format == PlotFormat::kPng && !OnPath("rsvg-convert")) {
    throw std::runtime_error(kRendererMissing);
  }
}

std::vector<std::string> WriteFigures(const std::vector<Figure>& figures,
                                      const std::vector<std::string>& stems, PlotFormat format,
                                      const FigureFileWriter& write) {
  if (figures.size() != stems.size()) {
    throw std::invalid_argument("WriteFigures: one stem per figure");
  }
  // A PNG's drawing goes to a file of its own, so that an SVG already there (a run's, when
  // `dlc plot --format png` draws into its folder) is left as it was.
  if (format == PlotFormat::kSvg) {
    std::vector<std::string> written;
    for (size_t i = 0; i < figures.size(); ++i) {
      written.push_back(stems[i] + ".svg");
      write(written.back(), SvgFigure(figures[i]));
    }
    return written;
  }
  RequirePlotRenderer(format);  // before any drawing is written
  std::vector<std::string> drawings;  // the .png.svg files, each gone once it is a PNG
  try {
    for (size_t i = 0; i < figures.size(); ++i) {
      drawings.push_back(stems[i] + ".png.svg");
      WriteSvgFigure(figures[i], drawings.back());
    }
  } catch (...) {
    RemoveAll(drawings);
    throw;
  }
  std::vector<std::string> written = drawings;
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
      running.emplace_back(written[i], stems[i] + ".render.png", stems[i] + ".render.log");
      written[i] = stems[i] + ".png";
    }
  } catch (...) {  // a fork failed: leave no child behind, nor a drawing
    for (; !running.empty(); running.pop_front()) running.front().Finish();
    RemoveAll(drawings);
    throw;
  }
  for (; !running.empty(); running.pop_front()) errors[finished++] = running.front().Finish();
  std::vector<std::string> rendered;  // the .render.png files, each gone once it is written
  for (const std::string& stem : stems) rendered.push_back(stem + ".render.png");
  for (const std::string& error : errors) {  // the first figure's error, whatever finished first
    if (!error.empty()) {
      RemoveAll(drawings);
      RemoveAll(rendered);
      throw std::runtime_error(error);
    }
  }
  try {
    for (size_t i = 0; i < figures.size(); ++i) write(written[i], ReadWhole(rendered[i]));
  } catch (...) {
    RemoveAll(rendered);
    throw;
  }
  RemoveAll(rendered);
  return written;
}

}  // namespace dlc
