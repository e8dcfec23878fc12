#include "livecanvas/deterministic_random.h"
#include "livecanvas/intelligent_scissors.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>
#include <vector>

using namespace livecanvas;

namespace {

// A light noisy background (0.8 ± 0.05) with a dark (0.2) antialiased shape whose coverage of
// the pixel at distance d from (cx, cy) is coverage(d).
ScissorsGrey shape_image(int w, int h, double cx, double cy, const std::function<double(double)>& coverage,
                         std::uint64_t seed = 7) {
  DeterministicRandom random(seed);
  ScissorsGrey g(h, w);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const double d = std::hypot(c + 0.5 - cx, r + 0.5 - cy);
      const double a = std::clamp(coverage(d), 0.0, 1.0);
      g(r, c) = static_cast<float>(0.8 - 0.6 * a + random.uniform(-0.05, 0.05));
    }
  return g;
}

// A circle outline about 1 px wide.
ScissorsGrey ring_image(int w, int h, double cx, double cy, double radius) {
  return shape_image(w, h, cx, cy, [=](double d) { return 1.0 - std::abs(d - radius); });
}

ScissorsGrey disc_image(int w, int h, double cx, double cy, double radius) {
  return shape_image(w, h, cx, cy, [=](double d) { return radius + 0.5 - d; });
}

Eigen::RowVector2d on_circle(double cx, double cy, double r, double degrees) {
  const double t = degrees * M_PI / 180.0;
  return Eigen::RowVector2d(cx + r * std::cos(t), cy + r * std::sin(t));
}

// Every point a pixel centre and each an 8-neighbour of the one before (cyclically if closed).
void expect_connected(const Points2& path, bool closed) {
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    EXPECT_EQ(path(i, 0) - std::floor(path(i, 0)), 0.5);
    EXPECT_EQ(path(i, 1) - std::floor(path(i, 1)), 0.5);
    if (i + 1 == path.rows() && !closed) break;
    const Eigen::Index j = (i + 1) % path.rows();
    const double dx = std::abs(path(j, 0) - path(i, 0)), dy = std::abs(path(j, 1) - path(i, 1));
    EXPECT_TRUE(std::max(dx, dy) == 1.0) << "points " << i << " and " << j << " are not 8-neighbours";
  }
}

double shoelace(const Points2& loop) {
  double a = 0.0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) {
    const Eigen::Index j = (i + 1) % loop.rows();
    a += loop(i, 0) * loop(j, 1) - loop(j, 0) * loop(i, 1);
  }
  return 0.5 * a;
}

using livecanvas::test::invalid_argument_message;

}  // namespace

TEST(IntelligentScissors, PathFollowsACircleOutlineWhereTheStraightLineDoesNot) {
  const double cx = 100, cy = 90, r = 60;
  const ScissorsImage image = scissors_precompute(ring_image(200, 180, cx, cy, r));
  const Eigen::RowVector2d a = on_circle(cx, cy, r, 10), b = on_circle(cx, cy, r, 110);
  ScissorsSearch search(image, a);
  const Points2 path = search.path_to(b);
  expect_connected(path, false);
  EXPECT_EQ(path(0, 0), std::floor(a(0)) + 0.5);
  EXPECT_EQ(path(path.rows() - 1, 1), std::floor(b(1)) + 0.5);
  EXPECT_GT(path.rows(), 90);  // the arc is 105 px long; the chord 92
  // A line has an edge on each side, and the path follows one of them (the seeds' own pixels
  // may sit in the line's dark middle): about 1.1 px from the line's centre, pixel centres up
  // to 1.6 px away.
  double mean = 0.0;
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    const double d = std::abs(std::hypot(path(i, 0) - cx, path(i, 1) - cy) - r);
    EXPECT_LE(d, 2.0) << "point " << i << " (" << path(i, 0) << ", " << path(i, 1) << ")";
    mean += d / path.rows();
  }
  EXPECT_LE(mean, 1.3);
  // The chord's middle is 21 px inside the circle.
  const Eigen::RowVector2d mid = 0.5 * (a + b);
  EXPECT_GT(r - std::hypot(mid(0) - cx, mid(1) - cy), 15.0);
}

TEST(IntelligentScissors, LoopFromFiveSeedsEnclosesTheDisc) {
  const double cx = 130, cy = 120, r = 90;
  const ScissorsImage image = scissors_precompute(disc_image(260, 240, cx, cy, r));
  Points2 seeds(5, 2);
  for (int i = 0; i < 5; ++i) seeds.row(i) = on_circle(cx, cy, r, 15 + 72 * i);
  const Loop loop = scissors_loop(image, seeds);
  expect_connected(loop, true);
  EXPECT_NE(loop.row(0), loop.row(loop.rows() - 1));  // the closing point is not repeated
  const double area = M_PI * r * r;
  EXPECT_NEAR(shoelace(loop), area, 0.01 * area);  // counter-clockwise seeds: a positive area
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
    EXPECT_LE(std::abs(std::hypot(loop(i, 0) - cx, loop(i, 1) - cy) - r), 1.5) << "point " << i;
  // The loop passes through every seed's pixel.
  for (int i = 0; i < 5; ++i) {
    const Eigen::RowVector2d centre(std::floor(seeds(i, 0)) + 0.5, std::floor(seeds(i, 1)) + 0.5);
    bool found = false;
    for (Eigen::Index k = 0; k < loop.rows(); ++k) found = found || loop.row(k) == centre;
    EXPECT_TRUE(found) << "seed " << i;
  }
}

TEST(IntelligentScissors, LineWeightsTraceALineAlongItsMiddle) {
  // The same kind of 1 px outline as above: with the line settings the path keeps to the line's
  // darkest middle instead of one of its two edges, so four seeds give the circle's area.
  const double cx = 130, cy = 125, r = 100;
  const ScissorsImage image = scissors_precompute(ring_image(260, 250, cx, cy, r), scissors_line_settings());
  Points2 seeds(4, 2);
  for (int i = 0; i < 4; ++i) seeds.row(i) = on_circle(cx, cy, r, 20 + 90 * i);
  const Loop loop = scissors_loop(image, seeds);
  expect_connected(loop, true);
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
    EXPECT_LE(std::abs(std::hypot(loop(i, 0) - cx, loop(i, 1) - cy) - r), 1.1) << "point " << i;
  // An 8-connected path through pixel centres cuts the circle's curve a little: -0.2 % here.
  EXPECT_NEAR(shoelace(loop), M_PI * r * r, 0.005 * M_PI * r * r);
  // With the edge settings the same seeds follow an edge of the line, a pixel off its middle.
  const Loop edges = scissors_loop(scissors_precompute(ring_image(260, 250, cx, cy, r)), seeds);
  double mean = 0.0;
  for (Eigen::Index i = 0; i < edges.rows(); ++i)
    mean += std::abs(std::hypot(edges(i, 0) - cx, edges(i, 1) - cy) - r) / edges.rows();
  EXPECT_GT(mean, 0.6);
}

TEST(IntelligentScissors, DarknessWeightIsValidated) {
  ScissorsSettings s;
  s.darkness_weight = -1.0;
  EXPECT_EQ(invalid_argument_message([&] { scissors_precompute(ring_image(8, 8, 4, 4, 2), s); }),
            "scissors weights must be finite and >= 0, got (zero_crossing 0.43, direction 0.43, magnitude 0.14, "
            "darkness -1)");
}

TEST(IntelligentScissors, MapEqualsAPlainDijkstraReference) {
  const int w = 37, h = 29;
  DeterministicRandom random(3);
  ScissorsGrey g(h, w);
  for (int k = 0; k < w * h; ++k) g.data()[k] = static_cast<float>(random.uniform());
  const ScissorsImage image = scissors_precompute(g);
  const Eigen::RowVector2d seed(11.2, 17.9);
  const ScissorsMap map = scissors_map(image, seed);
  ASSERT_EQ(map.cost.rows(), h);
  ASSERT_EQ(map.cost.cols(), w);

  // Textbook Dijkstra with a binary heap over the same link costs.
  std::vector<long long> dist(w * h, -1);
  using Entry = std::pair<long long, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  heap.push({0, 17 * w + 11});
  while (!heap.empty()) {
    const auto [d, p] = heap.top();
    heap.pop();
    if (dist[p] >= 0) continue;
    dist[p] = d;
    const int x = p % w, y = p / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h || dist[qy * w + qx] >= 0) continue;
        const int c = image.link_cost(x, y, dx, dy);
        ASSERT_GE(c, 0);
        ASSERT_LE(c, kScissorsMaxLinkCost);
        heap.push({d + c, qy * w + qx});
      }
  }
  for (int p = 0; p < w * h; ++p) ASSERT_EQ(static_cast<long long>(map.cost.data()[p]), dist[p]) << "pixel " << p;

  // Each pixel's arrival link is a cheapest one: cost(q) = cost(p) + l(p, q).
  const int dxs[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dys[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  EXPECT_EQ(map.arrival(17, 11), 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x == 11 && y == 17) continue;
      const int k = map.arrival(y, x);
      ASSERT_LT(k, 8);
      const int px = x - dxs[k], py = y - dys[k];
      EXPECT_EQ(map.cost(y, x), map.cost(py, px) + static_cast<std::uint32_t>(image.link_cost(px, py, dxs[k], dys[k])));
    }
}

TEST(IntelligentScissors, ResumableSearchGivesTheMapsPaths) {
  const double cx = 80, cy = 70, r = 45;
  const ScissorsImage image = scissors_precompute(ring_image(170, 150, cx, cy, r));
  const Eigen::RowVector2d seed = on_circle(cx, cy, r, 200);
  const ScissorsMap map = scissors_map(image, seed);
  ScissorsSearch search(image, seed);
  std::int64_t settled = search.settled_count();
  // A cursor moving about, near and far, back to places already settled.
  const std::vector<Eigen::RowVector2d> cursor = {on_circle(cx, cy, r, 230), on_circle(cx, cy, r, 300),
                                                  on_circle(cx, cy, r, 250), Eigen::RowVector2d(3.5, 140.2),
                                                  on_circle(cx, cy, r, 20),  Eigen::RowVector2d(169.9, 0.0)};
  for (const Eigen::RowVector2d& c : cursor) {
    const Points2 path = search.path_to(c);
    EXPECT_TRUE(search.is_settled(c));
    EXPECT_EQ(path, scissors_path(map, c));
    EXPECT_GE(search.settled_count(), settled);
    settled = search.settled_count();
  }
  EXPECT_EQ(search.finished(), search.settled_count() == 170 * 150);
  // A close target settles far fewer pixels than the image.
  ScissorsSearch fresh(image, seed);
  fresh.extend_to(on_circle(cx, cy, r, 215));
  EXPECT_LT(fresh.settled_count(), 170 * 150 / 10);
  EXPECT_FALSE(fresh.is_settled(Eigen::RowVector2d(169.5, 149.5)));
  EXPECT_FALSE(fresh.is_settled(Eigen::RowVector2d(-1, 0)));
  // Finishing the search gives the map itself.
  const ScissorsMap taken = fresh.take_map();
  EXPECT_EQ(taken.cost, map.cost);
  EXPECT_EQ(taken.arrival, map.arrival);
}

TEST(IntelligentScissors, PathToTheSeedsOwnPixelIsOnePoint) {
  const ScissorsImage image = scissors_precompute(ring_image(40, 30, 20, 15, 8));
  ScissorsSearch search(image, Eigen::RowVector2d(5.2, 6.7));
  const Points2 path = search.path_to(Eigen::RowVector2d(5.9, 6.1));
  ASSERT_EQ(path.rows(), 1);
  EXPECT_EQ(path(0, 0), 5.5);
  EXPECT_EQ(path(0, 1), 6.5);
}

TEST(IntelligentScissors, IsDeterministic) {
  const ScissorsGrey g = ring_image(120, 100, 60, 50, 30);
  const ScissorsImage a = scissors_precompute(g), b = scissors_precompute(g);
  EXPECT_EQ(a.features, b.features);
  const Eigen::RowVector2d seed(30.5, 50.5);
  const ScissorsMap ma = scissors_map(a, seed), mb = scissors_map(b, seed);
  EXPECT_EQ(ma.cost, mb.cost);
  EXPECT_EQ(ma.arrival, mb.arrival);
  Points2 seeds(4, 2);
  seeds << 30.5, 50.5, 60.5, 20.5, 90.5, 50.5, 60.5, 80.5;
  EXPECT_EQ(scissors_loop(a, seeds), scissors_loop(b, seeds));
}

TEST(IntelligentScissors, LinkCostsOnARampFollowTheFormula) {
  // I = x/10: gradient (0.1, 0) everywhere inside, so D = (0, −1), fG = 0 there and no
  // zero-crossings (the Laplacian is 0): l = (wZ + wD·fD) / Σw, with fD = 2/3 across the ramp's
  // contour lines (along x), 0 along them (along y) and 1/3 diagonally.
  ScissorsGrey g(20, 20);
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 20; ++c) g(r, c) = 0.1f * c;
  const ScissorsImage image = scissors_precompute(g);
  const double wz = 255 * 0.43, wd = 255 * 0.43;
  EXPECT_NEAR(image.link_cost(10, 10, 1, 0), wz + wd * 2 / 3, 1.0);
  EXPECT_NEAR(image.link_cost(10, 10, -1, 0), wz + wd * 2 / 3, 1.0);
  EXPECT_NEAR(image.link_cost(10, 10, 0, 1), wz, 1.0);
  EXPECT_NEAR(image.link_cost(10, 10, 0, -1), wz, 1.0);
  EXPECT_NEAR(image.link_cost(10, 10, 1, 1), wz + wd / 3, 1.0);
  EXPECT_NEAR(image.link_cost(10, 10, -1, 1), wz + wd / 3, 1.0);
  // Only the ratios of the weights matter.
  ScissorsSettings doubled;
  doubled.zero_crossing_weight *= 2;
  doubled.direction_weight *= 2;
  doubled.magnitude_weight *= 2;
  EXPECT_EQ(scissors_precompute(g, doubled).features, image.features);
  // A flat image: fG = 1, no crossings, no direction.
  const ScissorsImage flat = scissors_precompute(ScissorsGrey::Constant(5, 6, 0.5f));
  // D is taken as +x where there is no gradient, so links along x cost no direction term.
  EXPECT_NEAR(flat.link_cost(2, 2, 1, 0), 255 * (0.43 + 0.14 / std::sqrt(2.0)), 1.0);
  EXPECT_NEAR(flat.link_cost(2, 2, 1, 1), 255 * (0.43 + 0.14) + 255 * 0.43 / 3, 1.0);
  EXPECT_THROW(image.link_cost(3, 3, 0, 0), std::invalid_argument);
  EXPECT_THROW(image.link_cost(3, 3, 2, 0), std::invalid_argument);
}

TEST(IntelligentScissors, TinyImages) {
  const ScissorsImage one = scissors_precompute(ScissorsGrey::Constant(1, 1, 0.3f));
  const ScissorsMap m = scissors_map(one, Eigen::RowVector2d(0.5, 0.5));
  EXPECT_EQ(m.cost(0, 0), 0u);
  EXPECT_EQ(scissors_path(m, Eigen::RowVector2d(0.1, 0.9)).rows(), 1);
  ScissorsGrey row(1, 9);
  row << 0, 0, 0, 1, 1, 1, 0, 0, 0;
  const ScissorsImage line = scissors_precompute(row);
  ScissorsSearch search(line, Eigen::RowVector2d(0, 0));
  EXPECT_EQ(search.path_to(Eigen::RowVector2d(8.5, 0.5)).rows(), 9);
  EXPECT_TRUE(search.finished());
}

TEST(IntelligentScissors, RejectsBadInputWithClearMessages) {
  EXPECT_EQ(invalid_argument_message([] { scissors_precompute(ScissorsGrey(0, 0)); }), "the scissors image has no pixels (0 by 0)");
  ScissorsGrey g = ScissorsGrey::Constant(48, 64, 0.5f);
  g(7, 3) = std::nanf("");
  EXPECT_EQ(invalid_argument_message([&] { scissors_precompute(g); }),
            "the scissors image has a non-finite value at pixel (x, y) = (3, 7)");
  g(7, 3) = INFINITY;
  EXPECT_THROW(scissors_precompute(g), std::invalid_argument);
  // Found by fuzz_images: values near the float limit overflow the gradients' squares and the
  // costs became NaN, converted to integers (UBSan).
  g(7, 3) = 3e38f;
  EXPECT_NE(invalid_argument_message([&] { scissors_precompute(g); }).find("grey values must lie within ±1e6"), std::string::npos);
  g(7, 3) = 0.5f;

  ScissorsSettings s;
  s.direction_weight = -0.1;
  EXPECT_NE(invalid_argument_message([&] { scissors_precompute(g, s); }).find("weights must be finite and >= 0"), std::string::npos);
  s = ScissorsSettings{};
  s.magnitude_weight = NAN;
  EXPECT_THROW(scissors_precompute(g, s), std::invalid_argument);
  s.zero_crossing_weight = s.direction_weight = s.magnitude_weight = 0.0;
  EXPECT_EQ(invalid_argument_message([&] { scissors_precompute(g, s); }), "scissors weights must not all be zero");
  s = ScissorsSettings{};
  s.min_edge_gradient = 1.5;
  EXPECT_NE(invalid_argument_message([&] { scissors_precompute(g, s); }).find("min_edge_gradient must be in [0, 1]"),
            std::string::npos);

  const ScissorsImage image = scissors_precompute(g);
  EXPECT_EQ(invalid_argument_message([&] { scissors_map(image, Eigen::RowVector2d(64, 10)); }),
            "the seed (x, y) = (64, 10) is outside the 64 by 48 image (0 <= x < 64, 0 <= y < 48)");
  EXPECT_THROW(ScissorsSearch(image, Eigen::RowVector2d(-0.01, 10)), std::invalid_argument);
  EXPECT_THROW(ScissorsSearch(image, Eigen::RowVector2d(NAN, 10)), std::invalid_argument);
  ScissorsSearch search(image, Eigen::RowVector2d(1, 1));
  EXPECT_EQ(invalid_argument_message([&] { search.path_to(Eigen::RowVector2d(5, 48.5)); }),
            "the target (x, y) = (5, 48.5) is outside the 64 by 48 image (0 <= x < 64, 0 <= y < 48)");
  const ScissorsMap map = scissors_map(image, Eigen::RowVector2d(1, 1));
  EXPECT_THROW(scissors_path(map, Eigen::RowVector2d(5, -1)), std::invalid_argument);
  EXPECT_THROW(scissors_path(ScissorsMap{}, Eigen::RowVector2d(0, 0)), std::invalid_argument);
  EXPECT_THROW(ScissorsSearch(ScissorsImage{}, Eigen::RowVector2d(0, 0)), std::invalid_argument);

  Points2 seeds(3, 2);
  seeds << 10.1, 10.2, 10.9, 10.8, 10.5, 10.5;  // one pixel
  EXPECT_EQ(invalid_argument_message([&] { scissors_loop(image, seeds); }),
            "scissors_loop needs at least 2 different seeds (seeds in different pixels), got 3 seed(s) in 1 pixel(s)");
  EXPECT_THROW(scissors_loop(image, Points2(0, 2)), std::invalid_argument);
  seeds.row(2) << 30, 60;
  EXPECT_EQ(invalid_argument_message([&] { scissors_loop(image, seeds); }),
            "scissors seed 2 (x, y) = (30, 60) is outside the 64 by 48 image (0 <= x < 64, 0 <= y < 48)");
  seeds.row(2) << 30, 20;  // two different seeds are enough
  const Loop loop = scissors_loop(image, seeds);
  expect_connected(loop, true);
}
