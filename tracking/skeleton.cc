#include "tracking/skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace octoarm::tracking {
namespace {

double StepLength(const cv::Point& a, const cv::Point& b) { return (a.x != b.x && a.y != b.y) ? std::sqrt(2.0) : 1.0; }

// Whether thinning deletes a pixel in sub-iteration `iter` (0 or 1) given
// its 8 neighbours p2..p9 (clockwise from north) as bits 0..7 of `code`:
// the conditions of OpenCV's ximgproc thinning, term by term.
bool Deletes(ThinningMethod method, int iter, int code) {
  int p[10] = {0, 0};
  for (int k = 0; k < 8; ++k) p[k + 2] = (code >> k) & 1;
  const int p2 = p[2], p3 = p[3], p4 = p[4], p5 = p[5], p6 = p[6], p7 = p[7], p8 = p[8], p9 = p[9];
  if (method == ThinningMethod::kZhangSuen) {
    const int a = (p2 == 0 && p3 == 1) + (p3 == 0 && p4 == 1) + (p4 == 0 && p5 == 1) + (p5 == 0 && p6 == 1) +
                  (p6 == 0 && p7 == 1) + (p7 == 0 && p8 == 1) + (p8 == 0 && p9 == 1) + (p9 == 0 && p2 == 1);
    const int b = p2 + p3 + p4 + p5 + p6 + p7 + p8 + p9;
    const int m1 = iter == 0 ? (p2 * p4 * p6) : (p2 * p4 * p8);
    const int m2 = iter == 0 ? (p4 * p6 * p8) : (p2 * p6 * p8);
    return a == 1 && b >= 2 && b <= 6 && m1 == 0 && m2 == 0;
  }
  const int c = ((!p2) & (p3 | p4)) + ((!p4) & (p5 | p6)) + ((!p6) & (p7 | p8)) + ((!p8) & (p9 | p2));
  const int n1 = (p9 | p2) + (p3 | p4) + (p5 | p6) + (p7 | p8);
  const int n2 = (p2 | p3) + (p4 | p5) + (p6 | p7) + (p8 | p9);
  const int n = std::min(n1, n2);
  const int m = iter == 0 ? ((p6 | p7 | (!p9)) & p8) : ((p2 | p3 | (!p5)) & p4);
  return c == 1 && n >= 2 && n <= 3 && m == 0;
}

struct DeletionTable {
  std::array<std::array<std::uint8_t, 256>, 2> deletes;
  explicit DeletionTable(ThinningMethod method) {
    for (int iter = 0; iter < 2; ++iter) {
      for (int code = 0; code < 256; ++code) deletes[iter][code] = Deletes(method, iter, code) ? 1 : 0;
    }
  }
};

}  // namespace

cv::Mat Thin(const cv::Mat& mask, ThinningMethod method) {
  CV_Assert(mask.type() == CV_8U);
  static const DeletionTable zhang_suen(ThinningMethod::kZhangSuen), guo_hall(ThinningMethod::kGuoHall);
  const DeletionTable& table = method == ThinningMethod::kGuoHall ? guo_hall : zhang_suen;
  // One pixel of zero padding around the mask, so every mask pixel has 8 neighbours.
  const int w = mask.cols + 2, h = mask.rows + 2;
  std::vector<std::uint8_t> image(static_cast<std::size_t>(w) * h, 0), queued(image.size(), 0);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    std::uint8_t* out = image.data() + static_cast<std::size_t>(y + 1) * w + 1;
    for (int x = 0; x < mask.cols; ++x) out[x] = row[x] ? 1 : 0;
  }
  const std::array<int, 8> offsets = {-w, -w + 1, 1, w + 1, w, w - 1, -1, -w - 1};  // p2..p9
  auto code = [&](int i) {
    int c = 0;
    for (int k = 0; k < 8; ++k) c |= image[i + offsets[k]] << k;
    return c;
  };
  // Only pixels with a background neighbour can be deleted (an interior
  // pixel fails both methods' conditions), so each sub-iteration examines
  // the current contour only; the result is the same as a full scan.
  std::vector<int> candidates, marked, next;
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      const int i = y * w + x;
      if (image[i] && code(i) != 255) {
        candidates.push_back(i);
        queued[i] = 1;
      }
    }
  }
  while (true) {
    bool changed = false;
    for (int iter = 0; iter < 2; ++iter) {
      marked.clear();
      for (int i : candidates) {
        if (table.deletes[iter][code(i)]) marked.push_back(i);
      }
      if (marked.empty()) continue;
      changed = true;
      for (int i : marked) image[i] = 0;
      next.clear();
      for (int i : candidates) {
        if (image[i]) {
          next.push_back(i);
        } else {
          queued[i] = 0;
        }
      }
      for (int i : marked) {
        for (int k = 0; k < 8; ++k) {
          const int j = i + offsets[k];
          if (image[j] && !queued[j]) {
            queued[j] = 1;
            next.push_back(j);
          }
        }
      }
      candidates.swap(next);
    }
    if (!changed) break;
  }
  cv::Mat thin(mask.size(), CV_8U);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* in = image.data() + static_cast<std::size_t>(y + 1) * w + 1;
    std::uint8_t* row = thin.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) row[x] = in[x] ? 255 : 0;
  }
  return thin;
}

SkeletonGraph SkeletonGraph::FromMask(const cv::Mat& mask, ThinningMethod method) {
  CV_Assert(mask.type() == CV_8U);
  const cv::Mat thin = Thin(mask, method);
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
