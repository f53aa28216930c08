#pragma once
// Zero-phase temporal smoothing of the fitted angles over frames (private to
// the stage): a first-difference Whittaker smoother, one lambda shared by
// all angle series, given as a time constant or chosen by generalised
// cross-validation.

#include <cstddef>
#include <functional>
#include <vector>

namespace octoarm::reconstruction {

// Minimises sum w_t (z_t - y_t)^2 + lambda sum (z_{t+1} - z_t)^2 (a
// tridiagonal solve). A sample of weight 0 is interpolated by its
// neighbours. y itself for lambda <= 0 or fewer than two samples.
std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w, double lambda);

// Trace of the smoother's hat matrix (I + lambda L)^-1 for n samples of
// unit weight, L the path-graph Laplacian: from its eigenvalues
// 2 - 2 cos(pi j / n), without forming the matrix.
double WhittakerHatTrace(int n, double lambda);

// lambda by generalised cross-validation, GCV = n RSS / (n - tr H)^2 summed
// over all `series` (each weighted by w: 1 for a fitted frame, 0 for a
// bridged one, which is left out of n and RSS). Searched on a log grid of
// lambda = (tau / dt)^2 with tau from dt/10 to 10 dt (41 points). 0 when
// the minimum is at the grid's lower edge (the data ask for no smoothing)
// or fewer than three samples have weight.
double ChooseSmoothingByGcv(const std::vector<std::vector<double>>& series, const std::vector<double>& w);
// The same over `count` series that `series(k, y)` writes into y one at a
// time, so that they need not all be in memory at once.
double ChooseSmoothingByGcv(std::size_t count, const std::function<void(std::size_t, std::vector<double>&)>& series,
                            const std::vector<double>& w);

}  // namespace octoarm::reconstruction
