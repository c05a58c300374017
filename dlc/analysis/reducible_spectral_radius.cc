#include "dlc/analysis/reducible_spectral_radius.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace dlc {
namespace {

using Eigen::Index;

// The strongly connected components of M's pattern by Tarjan's algorithm, iteratively (n can be
// thousands, too deep for recursion): each component's indices.
std::vector<std::vector<Index>> StronglyConnectedComponents(const Eigen::MatrixXd& matrix) {
  const Index n = matrix.rows();
  constexpr Index kUnvisited = -1;
  std::vector<Index> order(n, kUnvisited), low(n, 0), next_edge(n, 0), stack, path;
  std::vector<char> on_stack(n, 0);
  std::vector<std::vector<Index>> components;
  Index counter = 0;
  for (Index root = 0; root < n; ++root) {
    if (order[root] != kUnvisited) continue;
    path.push_back(root);
    order[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!path.empty()) {
      const Index v = path.back();
      bool descended = false;
      for (Index& j = next_edge[v]; j < n; ++j) {
        if (j == v || matrix(v, j) == 0.0) continue;
        if (order[j] == kUnvisited) {
          order[j] = low[j] = counter++;
          stack.push_back(j);
          on_stack[j] = 1;
          path.push_back(j);
          ++j;  // resume after this edge once j is done
          descended = true;
          break;
        }
        if (on_stack[j]) low[v] = std::min(low[v], order[j]);
      }
      if (descended) continue;
      path.pop_back();
      if (!path.empty()) low[path.back()] = std::min(low[path.back()], low[v]);
      if (low[v] == order[v]) {
        std::vector<Index> component;
        Index w = 0;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          component.push_back(w);
        } while (w != v);
        components.push_back(std::move(component));
      }
    }
  }
  return components;
}

}  // namespace

double ReducibleSpectralRadius(const Eigen::MatrixXd& matrix) {
  if (matrix.rows() != matrix.cols()) {
    throw std::invalid_argument("spectral radius: matrix is " + std::to_string(matrix.rows()) +
                                "x" + std::to_string(matrix.cols()) + ", expected square");
  }
  double radius = 0.0;
  for (std::vector<Index>& component : StronglyConnectedComponents(matrix)) {
    if (component.size() == 1) {
      radius = std::max(radius, std::abs(matrix(component[0], component[0])));
      continue;
    }
    std::sort(component.begin(), component.end());
    const Eigen::MatrixXd block = matrix(component, component);
    radius = std::max(radius, block.eigenvalues().cwiseAbs().maxCoeff());
  }
  return radius;
}

}  // namespace dlc
