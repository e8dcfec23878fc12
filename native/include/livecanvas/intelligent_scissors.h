#pragma once
// Thesis §4.2, the "magic wand": Mortensen–Barrett intelligent scissors (Mortensen & Barrett
// 1995, "Intelligent Scissors for Image Composition"). A boundary between two points is the
// cheapest 8-connected pixel path under a local cost that is low on strong, smoothly turning
// edges, so that a few clicks trace an outline.
//
// Coordinates: (x, y) in pixels, x to the right along a row, y up; row 0 is the BOTTOM row, as
// Blender stores pixels. Pixel (column c, row r) covers [c, c+1] × [r, r+1] (the convention of
// draw_dots.h and trace_alpha_contours.h), so a point (x, y) lies in pixel (⌊x⌋, ⌊y⌋) and paths
// are returned through pixel centres (c + 0.5, r + 0.5), ready to be used as a region's loop.
//
// Local cost of the link p → q between 8-neighbours (all three features in [0, 1]):
//   l(p, q) = (wZ·fZ(q) + wD·fD(p, q) + wG·s(p, q)·fG(q) + wI·s(p, q)·fI(q)) / (wZ + wD + wG + wI)
//   fZ  0 on a Laplacian zero-crossing pixel (of the pair across the crossing, the one whose
//       Laplacian is closer to zero), 1 elsewhere; the Laplacian is that of the image smoothed
//       by a 3 by 3 binomial filter. Crossings at pixels whose gradient is below
//       ScissorsSettings::min_edge_gradient × the image's largest gradient are noise and ignored.
//   fG  1 − G / max G, G the Sobel gradient magnitude; s = 1 for diagonal links and 1/√2 for
//       orthogonal ones (the paper's scaling: a diagonal link covers √2 times the distance).
//   fI  (optional, weight wI, 0 by default) the brightness of q in the smoothed image, 0 at the
//       image's darkest and 1 at its brightest, scaled by the link length like fG. For line
//       art: a dark line has an edge on each side, and the edge features alone follow one side
//       or the other; with wI the path keeps to the line's darkest middle instead.
//   fD  (2 / 3π)(acos(D(p)·L) + acos(L·D(q))), D the unit vector perpendicular to the gradient
//       (gy, −gx)/G and L the unit link vector, ±(q − p), signed so that D(p)·L >= 0: low when
//       the link runs along the edge and the edge does not turn.
// Like the paper, link costs are quantised to small integers (0 … kScissorsMaxLinkCost; the
// direction of D to 1/256 of a turn) so that the shortest paths can use a circular bucket queue
// (Dial's algorithm): O(pixels), no heap. Everything is integer after the features, so results
// are exactly reproducible; among equal-cost paths the search's fixed expansion order decides.
//
// Use: scissors_precompute once per image (the features, shared by all seeds), then either
// scissors_map for the whole image from one seed, or a ScissorsSearch per seed for the live
// tool, which expands only as far as the cursor needs and keeps its state for the next move.
#include "livecanvas/points.h"
#include "livecanvas/region.h"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace livecanvas {

// #H by #W grey values (any finite range; about 0 … 1 for Blender images), row 0 at the bottom.
using ScissorsGrey = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Largest grey value accepted (in magnitude): a picture's are 0 … 1.
constexpr float kMaxScissorsValue = 1e6f;

// The largest quantised link cost: a link's cost is an integer in [0, kScissorsMaxLinkCost],
// l(p, q) × 255 rounded (the direction term and the rest are rounded separately, hence 256).
constexpr int kScissorsMaxLinkCost = 256;

struct ScissorsSettings {
  // wZ, wD, wG: the weights of the zero-crossing, gradient-direction and gradient-magnitude
  // features (the paper's and OpenCV's defaults). Each >= 0, not all zero; only their ratios
  // matter.
  double zero_crossing_weight = 0.43;
  double direction_weight = 0.43;
  double magnitude_weight = 0.14;
  // wI, the weight of the darkness feature fI: 0 traces edges (the paper); line art wants most
  // of the weight here (scissors_line_settings).
  double darkness_weight = 0.0;
  // A Laplacian zero-crossing counts only where the gradient magnitude is at least this
  // fraction of the image's largest; in [0, 1]. Without it, sensor noise in flat areas makes
  // zero-crossings everywhere and fZ says nothing. 0 keeps every crossing.
  double min_edge_gradient = 0.05;
};

// Weights for tracing along dark lines (pencil or ink line art) rather than along edges:
// mostly darkness, some direction smoothness, a little gradient.
ScissorsSettings scissors_line_settings();

// The per-pixel features of one image: the precompute step. 4 bytes per pixel (33 MB at 4K);
// the computation needs 12 more bytes per pixel while it runs.
struct ScissorsImage {
  int width = 0, height = 0;
  // (#H + 2) by (#W + 2), row-major from the bottom row, pixel (x, y) at (y + 1)(W + 2) + x + 1:
  // a border of one pixel (0) lets the search skip bounds tests. Per pixel: bits 0–7 the
  // quantised cost of entering it by an orthogonal link without the direction term, bits 8–15
  // the same by a diagonal link, bits 16–23 the direction of D(p) in 1/256 turns
  // counter-clockwise from +x (0 where there is no gradient).
  std::vector<std::uint32_t> features;
  // The direction term by angle: index a1 + a2 (each in 1/256 turns, a1 <= 64, a2 <= 128).
  std::array<std::uint8_t, 193> direction_cost{};

  // The quantised cost l(p, q) of the link from pixel (x, y) to its 8-neighbour (x + dx, y + dy),
  // dx, dy in {−1, 0, 1} not both 0; both pixels must be in the image (not checked: per link).
  int link_cost(int x, int y, int dx, int dy) const;
};

// Inputs:
//   grey      #H by #W finite grey values within ±kMaxScissorsValue, row 0 at the bottom; at least 1 by 1
//   settings  weights and the zero-crossing threshold
// Returns the features. Throws std::invalid_argument for an empty or too large image (more
//   than 2^31 pixels), non-finite values (naming the first such pixel), or bad settings.
ScissorsImage scissors_precompute(const ScissorsGrey& grey, const ScissorsSettings& settings = {});

// Cheapest paths from one seed to every pixel: the whole-image map.
struct ScissorsMap {
  int width = 0, height = 0;
  Eigen::Vector2i seed;  // (column, row) of the seed pixel
  // #H by #W: the cost of the cheapest path from the seed to each pixel (sum of link costs).
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cost;
  // #H by #W: the direction 0 … 7 of the link that reaches each pixel on its cheapest path
  // ((1,0), (1,1), (0,1), (−1,1), (−1,0), (−1,−1), (0,−1), (1,−1)); 255 at the seed.
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> arrival;
};

// Inputs:
//   image  from scissors_precompute
//   seed   (x, y) in pixels, inside the image: 0 <= x < width, 0 <= y < height
// Returns the map. Throws std::invalid_argument for a seed outside the image, and
//   std::overflow_error if a path cost would pass 2^32 − 1 (only for images of billions of
//   expensive pixels in a row). The map is 5 bytes per pixel; making it needs 10 at the peak
//   (the search's arrays and the map's), plus the queue's frontier.
ScissorsMap scissors_map(const ScissorsImage& image, const Eigen::RowVector2d& seed);

// Inputs:
//   map     from scissors_map
//   target  (x, y) in pixels, inside the image
// Returns #P by 2 pixel centres from the seed's pixel to the target's, each an 8-neighbour of
//   the last (one point when the target is in the seed's pixel). Throws std::invalid_argument
//   for a target outside the image.
Points2 scissors_path(const ScissorsMap& map, const Eigen::RowVector2d& target);

// The live tool's search from one seed: Dijkstra with the bucket queue, stopped as soon as the
// pixel asked for is settled (its cheapest path is then final) and resumed from there on the
// next call, so that a mouse move costs only the pixels that the search had not yet reached.
// The paths are exactly scissors_map's. Holds a pointer to `image`, which must outlive it.
// Not thread-safe: one thread at a time per search (searches of one image may run in parallel).
class ScissorsSearch {
 public:
  // Throws std::invalid_argument for a seed outside the image. 5 bytes per pixel (with the
  // image's border).
  ScissorsSearch(const ScissorsImage& image, const Eigen::RowVector2d& seed);

  // Settles pixels until the target's pixel is settled; nothing to do if it already is.
  // Throws std::invalid_argument for a target outside the image.
  void extend_to(const Eigen::RowVector2d& target);
  // extend_to(target), then the #P by 2 path of pixel centres from the seed to the target.
  Points2 path_to(const Eigen::RowVector2d& target);
  // Whether the target's pixel is settled already (false outside the image).
  bool is_settled(const Eigen::RowVector2d& target) const;
  // The number of settled pixels so far, and whether every pixel is.
  std::int64_t settled_count() const { return settled_; }
  bool finished() const { return settled_ == static_cast<std::int64_t>(image_->width) * image_->height; }
  // Settles every pixel and gives the whole map; the search is left finished (and empty of
  // its arrays: call it last).
  ScissorsMap take_map();

 private:
  void expand(std::int64_t stop_pixel);  // until stop_pixel is settled, or all if −1
  std::int64_t pixel_of(const Eigen::RowVector2d& point, const char* what) const;

  const ScissorsImage* image_;
  int seed_x_, seed_y_;
  std::vector<std::uint32_t> dist_;  // tentative, then final, path costs; UINT32_MAX unreached
  std::vector<std::uint8_t> state_;  // bits 0–2 arrival direction, bit 3 reached, bit 7 settled
  std::vector<std::vector<std::uint32_t>> buckets_;  // circular: pixels by cost mod size
  std::uint64_t now_ = 0;     // the cost of the bucket being emptied
  std::int64_t queued_ = 0;   // entries in all buckets (stale ones included)
  std::int64_t settled_ = 0;
};

// Closes seeds into one boundary: the cheapest path seed 0 → seed 1 → … → last → seed 0.
// Inputs:
//   image  from scissors_precompute
//   seeds  #S by 2 (x, y) in pixels, inside the image; seeds in the same pixel as the one before
//          them (cyclically) are dropped
// Returns the closed loop, #P by 2 pixel centres, without repeating the first point at the end.
//   With two seeds the way back is often the way there, a loop with no area: use three or more
//   for an outline. Throws std::invalid_argument for a seed outside the image or fewer than 2
//   seeds in different pixels.
Loop scissors_loop(const ScissorsImage& image, const Points2& seeds);

}  // namespace livecanvas
