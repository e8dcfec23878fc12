#include "livecanvas/weighted_voronoi_stipples.h"

#include "livecanvas/deterministic_random.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

using namespace livecanvas;

namespace {

// #H by #W row-major, row 0 at the bottom, f evaluated at pixel centres.
std::vector<float> image(int w, int h, const std::function<double(double, double)>& f) {
  std::vector<float> d(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) d[static_cast<std::size_t>(j) * w + i] = static_cast<float>(f(i + 0.5, j + 0.5));
  return d;
}

// A radial dark blob on a gentle gradient: uneven enough that Lloyd has real work to do.
std::vector<float> blob_and_gradient(int w, int h) {
  return image(w, h, [&](double x, double y) {
    const double r2 = (x - 0.35 * w) * (x - 0.35 * w) + (y - 0.6 * h) * (y - 0.6 * h);
    return 0.1 + 0.4 * x / w + std::exp(-r2 / (0.02 * w * h));
  });
}

double total(const std::vector<float>& d) {
  double t = 0.0;
  for (float v : d) t += v;
  return t;
}

bool same_bits(const Points2& a, const Points2& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

double min_pair_distance(const Points2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (Eigen::Index j = i + 1; j < p.rows(); ++j) best = std::min(best, (p.row(i) - p.row(j)).norm());
  return best;
}

using livecanvas::test::invalid_argument_message;

}  // namespace

TEST(StippleTest, StripCountsFollowGradientDarkness) {
  const int w = 400, h = 200;
  const std::vector<float> d = image(w, h, [&](double x, double) { return x / w; });
  StippleSettings s;
  s.seed = 7;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 1500, s);
  ASSERT_EQ(r.points.rows(), 1500);
  const int strips = 10;
  std::vector<double> count(strips, 0.0), dark(strips, 0.0);
  for (Eigen::Index k = 0; k < r.points.rows(); ++k) {
    ASSERT_GE(r.points(k, 0), 0.0);
    ASSERT_LE(r.points(k, 0), w);
    count[std::min(strips - 1, static_cast<int>(r.points(k, 0) / (w / strips)))] += 1.0;
  }
  for (int i = 0; i < w; ++i) dark[i / (w / strips)] += d[i] / (w / strips);
  const double mc = 1500.0 / strips, md = std::accumulate(dark.begin(), dark.end(), 0.0) / strips;
  double sxy = 0, sxx = 0, syy = 0;
  for (int k = 0; k < strips; ++k) {
    sxy += (count[k] - mc) * (dark[k] - md);
    sxx += (count[k] - mc) * (count[k] - mc);
    syy += (dark[k] - md) * (dark[k] - md);
  }
  EXPECT_GE(sxy / std::sqrt(sxx * syy), 0.95);
  // The darkest strip is 19 times as dark as the lightest: far more stipples there.
  EXPECT_GT(count[strips - 1], 5 * count[0]);
}

TEST(StippleTest, EnergyNeverIncreases) {
  const int w = 160, h = 120;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 30;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 600, s);
  ASSERT_EQ(r.iterations_run, 30);
  ASSERT_EQ(r.energy.size(), 31u);
  for (std::size_t k = 1; k < r.energy.size(); ++k) {
    EXPECT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12)) << "iteration " << k;
  }
  // Relaxation does real work: random samples are far from a centroidal diagram.
  EXPECT_LT(r.energy.back(), 0.7 * r.energy.front());
}

TEST(StippleTest, EnergyNeverIncreasesNearConvergence) {
  // Late iterations decrease the energy by tiny amounts: the integration must be accurate
  // enough not to turn them into increases.
  const int w = 64, h = 48;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 400;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 60, s);
  for (std::size_t k = 1; k < r.energy.size(); ++k) {
    ASSERT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12)) << "iteration " << k;
  }
  EXPECT_LT(r.energy[r.energy.size() - 2] - r.energy.back(), 1e-6 * r.energy.back());
}

TEST(StippleTest, EnergyMatchesBruteForceIntegration) {
  // The cells against brute force: nearest stipple by exhaustive search at 4000 points per
  // pixel along each row centre line (midpoint rule).
  const int w = 12, h = 9;
  DeterministicRandom rng(5);
  std::vector<float> d(static_cast<std::size_t>(w) * h);
  for (float& v : d) v = static_cast<float>(rng.uniform());
  Points2 p(7, 2);
  for (int k = 0; k < 7; ++k) p.row(k) << -1 + 14 * rng.uniform(), 1 + 7 * rng.uniform();  // some outside
  const StippleCells c = weighted_voronoi_cells(d.data(), w, h, p);
  ASSERT_TRUE(same_bits(c.points, p));
  const int sub = 4000;
  std::vector<double> mass(7, 0.0), mx(7, 0.0), my(7, 0.0);
  double energy = 0.0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      for (int q = 0; q < sub; ++q) {
        const double x = i + (q + 0.5) / sub, y = j + 0.5, rho = d[static_cast<std::size_t>(j) * w + i] / double(sub);
        int best = 0;
        double bd = 1e300;
        for (int k = 0; k < 7; ++k) {
          const double dd = (x - p(k, 0)) * (x - p(k, 0)) + (y - p(k, 1)) * (y - p(k, 1));
          if (dd < bd) bd = dd, best = k;
        }
        mass[best] += rho;
        mx[best] += rho * x;
        my[best] += rho * y;
        energy += rho * bd;
      }
    }
  }
  EXPECT_NEAR(c.energy, energy, 1e-4 * energy);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(c.mass(k), mass[k], 1e-3) << k;
    if (mass[k] > 0.5) {
      EXPECT_NEAR(c.centroids(k, 0), mx[k] / mass[k], 1e-3) << k;
      EXPECT_NEAR(c.centroids(k, 1), my[k] / mass[k], 1e-3) << k;
    }
  }
}

TEST(StippleTest, SameInputsSameBitsOtherSeedOtherPoints) {
  const int w = 120, h = 90;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 10;
  const StippleResult a = weighted_voronoi_stipples(d.data(), w, h, 300, s);
  const StippleResult b = weighted_voronoi_stipples(d.data(), w, h, 300, s);
  EXPECT_TRUE(same_bits(a.points, b.points));
  EXPECT_EQ(std::memcmp(a.mass.data(), b.mass.data(), sizeof(double) * a.mass.size()), 0);
  EXPECT_EQ(a.energy, b.energy);
  s.seed = 2;
  const StippleResult c = weighted_voronoi_stipples(d.data(), w, h, 300, s);
  EXPECT_FALSE(same_bits(a.points, c.points));
  EXPECT_GT((a.points - c.points).rowwise().norm().mean(), 1.0);
}

TEST(StippleTest, AnyThreadCountGivesTheSameBits) {
  const int w = 160, h = 120;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 8;
  s.threads = 1;
  const StippleResult one = weighted_voronoi_stipples(d.data(), w, h, 3000, s);
  for (const int threads : {2, 3, 8}) {
    s.threads = threads;
    const StippleResult many = weighted_voronoi_stipples(d.data(), w, h, 3000, s);
    EXPECT_TRUE(same_bits(one.points, many.points)) << threads << " threads";
    EXPECT_EQ(std::memcmp(one.mass.data(), many.mass.data(), sizeof(double) * one.mass.size()), 0) << threads;
    EXPECT_EQ(one.energy, many.energy) << threads << " threads";
  }
  const StippleCells a = weighted_voronoi_cells(d.data(), w, h, one.points, 1, 1);
  const StippleCells b = weighted_voronoi_cells(d.data(), w, h, one.points, 1, 4);
  EXPECT_TRUE(same_bits(a.centroids, b.centroids));
  EXPECT_EQ(a.energy, b.energy);
  s.threads = -1;
  EXPECT_NE(invalid_argument_message([&] { weighted_voronoi_stipples(d.data(), w, h, 10, s); }).find("thread count"),
            std::string::npos);
}

TEST(StippleTest, UniformDensityOnePointGoesToCentre) {
  const int w = 37, h = 20;
  const std::vector<float> d(static_cast<std::size_t>(w) * h, 0.25f);
  Points2 start(1, 2);
  start << 3.3, 17.9;
  StippleSettings s;
  s.iterations = 2;
  const StippleResult r = relax_weighted_voronoi(d.data(), w, h, start, s);
  EXPECT_NEAR(r.points(0, 0), 18.5, 1e-9);
  EXPECT_NEAR(r.points(0, 1), 10.0, 1e-9);
  EXPECT_NEAR(r.mass(0), 0.25 * w * h, 1e-9);
}

TEST(StippleTest, UniformDensityTwoPointsGoToHalfCentres) {
  const int w = 40, h = 20;
  const std::vector<float> d(static_cast<std::size_t>(w) * h, 1.0f);
  Points2 start(2, 2);
  start << 3.0, 4.0, 35.0, 17.0;  // an oblique bisector at first
  StippleSettings s;
  s.iterations = 300;
  const StippleResult r = relax_weighted_voronoi(d.data(), w, h, start, s);
  EXPECT_NEAR(r.points(0, 0), 10.0, 1e-9);
  EXPECT_NEAR(r.points(0, 1), 10.0, 1e-9);
  EXPECT_NEAR(r.points(1, 0), 30.0, 1e-9);
  EXPECT_NEAR(r.points(1, 1), 10.0, 1e-9);
  EXPECT_NEAR(r.mass(0), 400.0, 1e-9);
  EXPECT_NEAR(r.mass(1), 400.0, 1e-9);
}

TEST(StippleTest, NoStipplesInWhiteAreas) {
  // Dark left half (a convex region), white right half: the samples land in the dark half
  // and every centroid of the dark measure stays there.
  const int w = 100, h = 60;
  const std::vector<float> d = image(w, h, [&](double x, double y) { return x < 50 ? 0.5 + y / h : 0.0; });
  StippleSettings s;
  s.iterations = 0;
  const StippleResult sampled = weighted_voronoi_stipples(d.data(), w, h, 400, s);
  s.iterations = 20;
  const StippleResult relaxed = weighted_voronoi_stipples(d.data(), w, h, 400, s);
  EXPECT_LE(sampled.points.col(0).maxCoeff(), 50.0);
  EXPECT_LE(relaxed.points.col(0).maxCoeff(), 50.0);
  EXPECT_GT(relaxed.mass.minCoeff(), 0.0);
}

TEST(StippleTest, MassSumsToDensityIntegral) {
  const int w = 150, h = 110;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 15;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 500, s);
  ASSERT_EQ(r.mass.size(), 500);
  EXPECT_NEAR(r.mass.sum(), total(d), 1e-9 * total(d));
  EXPECT_GT(r.mass.minCoeff(), 0.0);
  // Relaxed cells carry similar mass: stipple density follows darkness.
  EXPECT_LT(r.mass.maxCoeff(), 3.0 * r.mass.minCoeff());
}

TEST(StippleTest, CoincidentStartPointsAreSeparated) {
  const int w = 64, h = 32;
  const std::vector<float> d = blob_and_gradient(w, h);
  Points2 start(50, 2);
  for (int k = 0; k < 50; ++k) start.row(k) << (k < 40 ? 20.0 : 44.5), 10.0;  // two stacks
  StippleSettings s;
  s.iterations = 40;
  const StippleResult r = relax_weighted_voronoi(d.data(), w, h, start, s);
  ASSERT_EQ(r.points.rows(), 50);
  EXPECT_TRUE(r.points.allFinite());
  EXPECT_GT(min_pair_distance(r.points), 1.0);
  EXPECT_GT(r.mass.minCoeff(), 0.0);
  EXPECT_NEAR(r.mass.sum(), total(d), 1e-9 * total(d));
  for (std::size_t k = 1; k < r.energy.size(); ++k) EXPECT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12));

  // A thousand stipples on one spot, evaluated once: each gets its own cell (those deep in
  // the cluster miss every row centre line, so they may carry no mass yet).
  const Points2 same = Points2::Constant(1000, 2, 7.0);
  const StippleCells c = weighted_voronoi_cells(d.data(), w, h, same);
  EXPECT_GT(min_pair_distance(c.points), 1e-6);
  EXPECT_LT((c.points.rowwise() - same.row(0)).rowwise().norm().maxCoeff(), 1.0);
  EXPECT_GE(c.mass.minCoeff(), 0.0);
  EXPECT_NEAR(c.mass.sum(), total(d), 1e-9 * total(d));
}

TEST(StippleTest, SteppedRelaxationMatchesRelaxAndOwnsItsDensity) {
  const int w = 90, h = 70;
  const Points2 start = [&] {
    const std::vector<float> d = blob_and_gradient(w, h);
    StippleSettings s;
    s.iterations = 0;
    return weighted_voronoi_stipples(d.data(), w, h, 250, s).points;
  }();
  std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 12;
  const StippleResult whole = relax_weighted_voronoi(d.data(), w, h, start, s);
  StippleRelaxation stepped(d.data(), w, h, start, s.seed);
  d.assign(d.size(), 0.0f);  // the relaxation keeps its own copy of the density
  for (int k = 0; k < 12; ++k) EXPECT_GE(stepped.step(), 0.0);
  const StippleResult r = stepped.result();
  EXPECT_TRUE(same_bits(r.points, whole.points));
  EXPECT_EQ(r.energy, whole.energy);
  EXPECT_EQ(r.iterations_run, 12);
}

TEST(StippleTest, KeptTriangulationGivesTheFreshDiagram) {
  // Late iterations move the kept triangulation's vertices and flip edges; the cells must be
  // those of a diagram built from scratch.
  const int w = 200, h = 150;
  const std::vector<float> d = blob_and_gradient(w, h);
  StippleSettings s;
  s.iterations = 25;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 1200, s);
  const StippleCells fresh = weighted_voronoi_cells(d.data(), w, h, r.points);
  EXPECT_TRUE(same_bits(fresh.points, r.points));
  EXPECT_NEAR(fresh.energy, r.energy.back(), 1e-12 * fresh.energy);
  EXPECT_LT((fresh.mass - r.mass).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(StippleTest, TinyAndCrowdedImages) {
  const float one = 0.75f;
  Points2 p(1, 2);
  p << 0.1, 0.9;
  const StippleResult single = relax_weighted_voronoi(&one, 1, 1, p);
  EXPECT_NEAR(single.points(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(single.points(0, 1), 0.5, 1e-12);
  EXPECT_NEAR(single.mass(0), 0.75, 1e-12);

  // Far more stipples than pixels: many cells miss every row centre line and stay put.
  const std::vector<float> d = image(4, 4, [](double x, double y) { return x + y; });
  const StippleResult crowded = weighted_voronoi_stipples(d.data(), 4, 4, 300);
  EXPECT_TRUE(crowded.points.allFinite());
  EXPECT_NEAR(crowded.mass.sum(), total(d), 1e-9 * total(d));
  for (std::size_t k = 1; k < crowded.energy.size(); ++k) {
    EXPECT_LE(crowded.energy[k], crowded.energy[k - 1] * (1 + 1e-12));
  }

  // A start point far outside the image: its cell misses the image, so it stays put.
  Points2 far(3, 2);
  far << 1.0, 1.0, 3.0, 3.0, -5000.0, 2.0;
  const StippleResult f = relax_weighted_voronoi(d.data(), 4, 4, far);
  EXPECT_EQ(f.points(2, 0), -5000.0);
  EXPECT_EQ(f.mass(2), 0.0);
  EXPECT_NEAR(f.mass(0) + f.mass(1), total(d), 1e-9 * total(d));
}

TEST(StippleTest, StopsEarlyOnceSettled) {
  const int w = 50, h = 40;
  const std::vector<float> d(static_cast<std::size_t>(w) * h, 1.0f);
  StippleSettings s;
  s.iterations = 1000;
  s.stop_when_moved_below = 0.01;
  const StippleResult r = weighted_voronoi_stipples(d.data(), w, h, 30, s);
  EXPECT_GT(r.iterations_run, 1);
  EXPECT_LT(r.iterations_run, 1000);
  EXPECT_EQ(r.energy.size(), static_cast<std::size_t>(r.iterations_run) + 1);
  s.iterations = 0;
  const StippleResult none = weighted_voronoi_stipples(d.data(), w, h, 30, s);
  EXPECT_EQ(none.iterations_run, 0);
  EXPECT_EQ(none.energy.size(), 1u);
}

TEST(StippleTest, BadInputThrowsClearly) {
  const int w = 8, h = 4;
  std::vector<float> d(static_cast<std::size_t>(w) * h, 1.0f);
  StippleSettings s;
  auto run = [&s](const std::vector<float>& img, int ww, int hh, int count) {
    const float* p = img.data();
    return [&s, p, ww, hh, count] { weighted_voronoi_stipples(p, ww, hh, count, s); };
  };
  std::vector<float> negative = d, nan = d, inf = d, zero(d.size(), 0.0f);
  negative[5] = -0.5f;
  nan[6] = std::numeric_limits<float>::quiet_NaN();
  inf[7] = std::numeric_limits<float>::infinity();
  EXPECT_NE(invalid_argument_message(run(negative, w, h, 10)).find(">= 0"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(nan, w, h, 10)).find("finite"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(inf, w, h, 10)).find("finite"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(zero, w, h, 10)).find("zero everywhere"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(d, 0, h, 10)).find("at least 1 by 1"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(d, w, -3, 10)).find("at least 1 by 1"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(d, 1 << 15, 1 << 14, 10)).find("2^28"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(d, w, h, 0)).find("count"), std::string::npos);
  EXPECT_NE(invalid_argument_message(run(d, w, h, 10'000'001)).find("count"), std::string::npos);
  EXPECT_THROW(weighted_voronoi_stipples(nullptr, w, h, 10, s), std::invalid_argument);
  s.iterations = -1;
  EXPECT_NE(invalid_argument_message(run(d, w, h, 10)).find("iterations"), std::string::npos);
  s.iterations = 5;
  s.stop_when_moved_below = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(invalid_argument_message(run(d, w, h, 10)).find("stop_when_moved_below"), std::string::npos);
  s.stop_when_moved_below = 0.0;

  Points2 empty(0, 2), bad(2, 2);
  bad << 1.0, 1.0, std::numeric_limits<double>::quiet_NaN(), 2.0;
  EXPECT_NE(invalid_argument_message([&] { relax_weighted_voronoi(d.data(), w, h, empty, s); }).find("no start"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { relax_weighted_voronoi(d.data(), w, h, bad, s); }).find("start point 1"),
            std::string::npos);
  EXPECT_THROW(weighted_voronoi_cells(zero.data(), w, h, Points2::Zero(1, 2)), std::invalid_argument);
}
