#include "bind.h"
#include "converters.h"

#include "livecanvas/composite_faces.h"
#include "livecanvas/composite_over.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/draw_lines.h"
#include "livecanvas/draw_stamps.h"
#include "livecanvas/draw_strokes.h"
#include "livecanvas/load_texture.h"

#include <algorithm>
#include <memory>
#include <utility>

namespace livecanvas::python {

namespace {

DrawSettings with_threads(int threads) {
  DrawSettings s;
  s.threads = threads;
  return s;
}

py::array_t<float> texture_array(const Texture& t) {
  py::array_t<float> out({t.height, t.width, 4});
  std::copy(t.rgba.begin(), t.rgba.end(), out.mutable_data());
  return out;
}

struct TextureSet {
  std::vector<MipTexture> textures;
};

}  // namespace

void bind_raster(py::module_& m) {
  m.def("draw_dots",
        [](FrameArray frame, const Points2& centers, const Eigen::VectorXd& radii, const Colors& colors, int threads,
           bool blank) {
          Frame f = frame_of(frame);
          const DrawSettings s = with_threads(threads);
          py::gil_scoped_release release;
          draw_dots(centers, radii, colors, s, f, blank);
        },
        py::arg("frame"), py::arg("centers"), py::arg("radii"), py::arg("colors"), py::arg("threads") = 0,
        py::arg("blank") = false,
        "DOTS style: antialiased discs (exact area coverage) composited in order over a premultiplied RGBA frame "
        "(H, W, 4) float32, row 0 at the bottom; pixels; bit-identical for any thread count (0 = all cores). "
        "blank=True (here and in the other draw calls): the frame is taken as transparent whatever it holds, "
        "and every pixel is written (cleared as it is drawn).");
  m.def("draw_lines",
        [](FrameArray frame, const Points2& a, const Points2& b, const Eigen::VectorXd& widths, const Colors& colors,
           int threads, bool blank) {
          Frame f = frame_of(frame);
          const DrawSettings s = with_threads(threads);
          py::gil_scoped_release release;
          draw_lines(a, b, widths, colors, s, f, blank);
        },
        py::arg("frame"), py::arg("a"), py::arg("b"), py::arg("widths"), py::arg("colors"), py::arg("threads") = 0,
        py::arg("blank") = false,
        "MESH style: antialiased butt-capped lines a[i] → b[i] composited in order over the frame (blank: as "
        "draw_dots).");
  m.def("load_texture", [](const std::string& path) {
          Texture t;
          {
            py::gil_scoped_release release;
            t = load_texture(path);
          }
          return texture_array(t);
        },
        py::arg("path"), "A texture file read with OpenImageIO: (H, W, 4) float32 premultiplied linear RGBA, row 0 "
                         "at the bottom (8- and 16-bit files are decoded from sRGB).");
  // Before draw_stamps, so that its signature names the class.
  py::class_<TextureSet, std::shared_ptr<TextureSet>>(m, "TextureSet", "Textures with their mipmaps, for draw_stamps.")
      .def(py::init([](const std::vector<Image>& images) {
             auto set = std::make_shared<TextureSet>();
             for (const Image& image : images) {
               check_image(image, "a texture");
               set->textures.push_back(build_mipmaps(texture_from_pixels(
                   image.data(), static_cast<int>(image.shape(1)), static_cast<int>(image.shape(0)), true)));
             }
             return set;
           }),
           py::arg("images"), "From (H, W, 4) float32 premultiplied linear RGBA images, row 0 at the bottom.")
      .def("__len__", [](const TextureSet& s) { return s.textures.size(); });
  m.def("draw_stamps",
        // Ref: C-contiguous arrays of the right types are read where they lie (a 100k-stamp
        // frame's are 6.8 MB, and copies into fresh memory cost 3 ms of page faults); others
        // are converted.
        [](FrameArray frame, const Eigen::Ref<const Points2>& centers,
           const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>& axes,
           const Eigen::Ref<const Colors>& colors, const Eigen::Ref<const Eigen::VectorXi>& texture_index,
           const TextureSet& textures, int threads, bool blank) {
          Frame f = frame_of(frame);
          const DrawSettings s = with_threads(threads);
          py::gil_scoped_release release;
          draw_stamps(centers, axes, colors, texture_index, textures.textures, s, f, blank);
        },
        py::arg("frame"), py::arg("centers"), py::arg("axes"), py::arg("colors"), py::arg("texture_index"),
        py::arg("textures"), py::arg("threads") = 0, py::arg("blank") = false,
        "BRUSH-type stamps: stamp i covers centers[i] + s·u + t·v (axes[i] = ux, uy, vx, vy; s, t in [-1/2, 1/2]), "
        "textured (bilinear, mipmapped) and tinted by colors[i], composited in order. blank=True: the frame is "
        "taken as transparent whatever it holds, and every pixel is written (cleared as it is drawn).");
  m.def("composite_over",
        [](FrameArray dst, FrameArray src, int threads, const py::object& below) {
          Frame d = frame_of(dst), s = frame_of(src);
          if (below.is_none()) {
            py::gil_scoped_release release;
            composite_over(d, s, threads);
            return;
          }
          const Image b = Image::ensure(below);
          if (!b) throw std::invalid_argument("below must be a float32 array (H, W, 4)");
          check_image(b, "below");
          // Only read: a frame kept read-only (the paper) is composited under without a copy.
          const Frame under{static_cast<int>(b.shape(1)), static_cast<int>(b.shape(0)), const_cast<float*>(b.data())};
          py::gil_scoped_release release;
          composite_over(under, s, threads, d);
        },
        py::arg("dst"), py::arg("src"), py::arg("threads") = 0, py::arg("below") = py::none(),
        "dst = src over dst, premultiplied RGBA frames; with below, dst = src over below (dst's old pixels "
        "unread).");
  m.def("draw_strokes",
        [](FrameArray frame, Points2 points, Eigen::VectorXd widths, const py::object& first, Colors colors,
           int threads, bool blank) {
          Frame f = frame_of(frame);
          // The converted arrays are moved in, not copied again (a PAINTERLY frame's are ~9 MB).
          Strokes strokes;
          strokes.points = std::move(points);
          strokes.widths = std::move(widths);
          strokes.first = to_offsets(first, "first");
          strokes.colors = std::move(colors);
          const DrawSettings s = with_threads(threads);
          py::gil_scoped_release release;
          draw_strokes(strokes, s, f, blank);
        },
        py::arg("frame"), py::arg("points"), py::arg("widths"), py::arg("first"), py::arg("colors"),
        py::arg("threads") = 0, py::arg("blank") = false,
        "Polyline strokes (stroke k = points[first[k]:first[k+1]], width per point), each the union of its "
        "round-capped segments, composited in order (blank: as draw_dots).");
  m.def("composite_faces",
        [](FrameArray frame, const Points2& vertices, const Tris& triangles, const Colors& colors, int samples_per_axis,
           int threads) {
          Frame f = frame_of(frame);
          py::gil_scoped_release release;
          composite_faces(vertices, triangles, colors, samples_per_axis, f, threads);
        },
        py::arg("frame"), py::arg("vertices"), py::arg("triangles"), py::arg("colors"),
        py::arg("samples_per_axis") = 4, py::arg("threads") = 0,
        "FACES style: composite flat-filled, antialiased triangles over a premultiplied RGBA "
        "frame (H, W, 4) float32, row 0 at the bottom; vertices in pixels; on threads (0 = all cores), "
        "the same bits on any count.");
}

}  // namespace livecanvas::python
