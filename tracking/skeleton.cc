#include "tracking/skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include <opencv2/ximgproc.hpp>

namespace octoarm::tracking {
namespace {

double StepLength(const cv::Point& a, const cv::Point& b) {
  return (a.x != b.x && a.y != b.y) ? std::sqrt(2.0) : 1.0;
}

}  // namespace

SkeletonGraph SkeletonGraph::FromMask(const cv::Mat& mask, ThinningMethod method) {
  CV_Assert(mask.type() == CV_8U);
  cv::Mat thin;
  // One pixel of zero padding: thinning leaves pixels on the image edge alone.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::ximgproc::thinning(padded, thin,
                         method == ThinningMethod::kGuoHall ? cv::ximgproc::THINNING_GUOHALL
                                                            : cv::ximgproc::THINNING_ZHANGSUEN);
  thin = thin(cv::Rect(1, 1, mask.cols, mask.rows));
  SkeletonGraph graph;
  cv::Mat index(mask.size(), CV_32S, cv::Scalar(-1));
  for (int y = 0; y < thin.rows; ++y) {
    const std::uint8_t* row = thin.ptr<std::uint8_t>(y);
    for (int x = 0; x < thin.cols; ++x) {
      if (!row[x]) continue;
      index.at<int>(y, x) = static_cast<int>(graph.pixels_.size());
      graph.pixels_.emplace_back(x, y);
    }
  }
  auto at = [&](int x, int y) {
    return (x < 0 || y < 0 || x >= index.cols || y >= index.rows) ? -1 : index.at<int>(y, x);
  };
  graph.adjacency_.resize(graph.pixels_.size());
  graph.removed_.assign(graph.pixels_.size(), false);
  for (std::size_t v = 0; v < graph.pixels_.size(); ++v) {
    const cv::Point p = graph.pixels_[v];
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int u = at(p.x + dx, p.y + dy);
        if (u < 0) continue;
        if (dx != 0 && dy != 0 && (at(p.x + dx, p.y) >= 0 || at(p.x, p.y + dy) >= 0)) continue;
        graph.adjacency_[v].push_back(u);
      }
    }
  }
  return graph;
}

std::vector<int> SkeletonGraph::Neighbors(int v) const {
  std::vector<int> out;
  for (int u : adjacency_[v]) {
    if (!removed_[u]) out.push_back(u);
  }
  return out;
}

int SkeletonGraph::Degree(int v) const {
  int degree = 0;
  for (int u : adjacency_[v]) degree += removed_[u] ? 0 : 1;
  return degree;
}

std::vector<int> SkeletonGraph::Endpoints() const {
  std::vector<int> out;
  for (int v = 0; v < size(); ++v) {
    if (!removed_[v] && Degree(v) == 1) out.push_back(v);
  }
  return out;
}

int SkeletonGraph::Nearest(const cv::Point2d& point) const {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int v = 0; v < size(); ++v) {
    if (removed_[v]) continue;
    const double dx = pixels_[v].x - point.x, dy = pixels_[v].y - point.y;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      best = v;
    }
  }
  return best;
}

int SkeletonGraph::PruneSpurs(const std::function<double(const cv::Point&)>& min_length_px, int passes) {
  int total = 0;
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<int> doomed;
    int branches = 0;
    for (int end : Endpoints()) {
      std::vector<int> chain = {end};
      int previous = -1, current = end;
      double length = 0;
      bool junction = false;
      while (true) {
        int next = -1;
        for (int u : Neighbors(current)) {
          if (u != previous) {
            next = u;
            break;
          }
        }
        if (next < 0) break;  // an isolated segment: nothing to prune it from.
        length += StepLength(pixels_[current], pixels_[next]);
        if (Degree(next) >= 3) {
          junction = true;
          if (length < min_length_px(pixels_[next])) {
            doomed.insert(doomed.end(), chain.begin(), chain.end());
            ++branches;
          }
          break;
        }
        chain.push_back(next);
        previous = current;
        current = next;
        if (chain.size() > pixels_.size()) break;  // a cycle without junctions.
      }
      (void)junction;
    }
    if (doomed.empty()) break;
    for (int v : doomed) removed_[v] = true;
    total += branches;
  }
  return total;
}

void SkeletonGraph::ShortestPaths(int source, std::vector<double>& distance_px, std::vector<int>& previous) const {
  distance_px.assign(pixels_.size(), std::numeric_limits<double>::infinity());
  previous.assign(pixels_.size(), -1);
  if (source < 0) return;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  distance_px[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance_px[v]) continue;
    for (int u : adjacency_[v]) {
      if (removed_[u]) continue;
      const double candidate = d + StepLength(pixels_[v], pixels_[u]);
      if (candidate < distance_px[u]) {
        distance_px[u] = candidate;
        previous[u] = v;
        queue.emplace(candidate, u);
      }
    }
  }
}

std::vector<int> SkeletonGraph::PathTo(int target, const std::vector<int>& previous) {
  std::vector<int> path;
  for (int v = target; v >= 0; v = previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace octoarm::tracking
