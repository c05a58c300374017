#include "plot/figure_file.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "plot/svg_figure.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRendererMissing =
    "rsvg-convert not found: apt-get install librsvg2-bin (or plots.format: svg)";

// Runs `rsvg-convert -f png -o png svg`, its messages into `log`. Returns false when the
// program is not on PATH; throws when it runs and fails.
bool Rasterize(const std::string& svg, const std::string& png, const std::string& log) {
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (child == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    const char* argv[] = {"rsvg-convert", "-f", "png", "-o", png.c_str(), svg.c_str(), nullptr};
    ::execvp(argv[0], const_cast<char* const*>(argv));
    ::_exit(errno == ENOENT ? 127 : 126);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream messages(log);
  std::stringstream text;
  text << messages.rdbuf();
  std::error_code ignored;
  fs::remove(log, ignored);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return false;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string said = text.str();
    while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
    throw std::runtime_error("rsvg-convert failed on " + svg + ": " +
                             (said.empty() ? "no message" : said));
  }
  return true;
}

}  // namespace

std::string WriteFigure(const Figure& figure, const std::string& stem, PlotFormat format) {
  const std::string svg = stem + ".svg";
  WriteSvgFigure(figure, svg);
  if (format == PlotFormat::kSvg) return svg;
  const std::string png = stem + ".png";
  if (!Rasterize(svg, png, stem + ".render.log")) throw std::runtime_error(kRendererMissing);
  std::error_code ignored;
  fs::remove(svg, ignored);
  return png;
}

}  // namespace dlc
