// Scan lines (SPEC §2.4, the paper's section II and Figure 2): for each fixed
// ground angle θ, the image of the ground ray P(s) = s (cos θ, sin θ, 0) from the
// robot's reference point, clipped to the image, to [min_range_m, max_range_m]
// (so always below the horizon), to rays in front of the camera, and to the
// robot-body mask; its pixels listed from near to far. Computed once per camera
// pose; traversing them classifies only those pixels (lazily, one table lookup
// each) and run-length encodes the classes.
//
//       image                           ground (robot frame, from above)
//   +-----------------+                      far
//   |   horizon . . . |                  \    |    /     ray k at θ_k = k · increment
//   |     \   |   /   |                   \   |   /
//   |      \  |  /    |   <- near          \  |  /
//   +-----------------+                     robot
//
// Pinhole cameras take a closed form (the ray's image is a straight segment);
// distorted ones a sampled, bisected and subdivided polyline.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/color_table.hpp"
#include "vsonar/image.hpp"
#include "vsonar/result.hpp"

namespace vsonar {

struct ScanOptions {
  // Spacing of the ground angles; 360 / angle_increment_deg must be a whole number.
  double angle_increment_deg = 5.0;
  // Part of each ground ray that is scanned, metres from the robot's reference point.
  double min_range_m = 0.0;
  double max_range_m = 4.0;
  // Polygon (pixels, [u, v] vertices) of the robot's own body in the image;
  // scan lines start after it and end where they enter it.
  std::vector<std::array<double, 2>> body_mask;
  // Noise (issue 13, decision in docs/algorithm.md §4): each scan pixel is
  // classified from the mean YUV of itself and `smooth_px` neighbours on either
  // side *across* the scan line (left/right for a steep line, above/below for a
  // flat one), so a boundary along the line stays where it is. 0 = the paper's
  // one lookup per pixel; at most 3.
  int smooth_px = 0;

  Status validate() const;
  int numAngles() const;
  double angleIncrementRad() const;
  // Angle of ray k, in (-π, π]: k · increment, wrapped.
  double angleRad(int k) const;
};

// Where a frame's bytes are: everything of an ImageView but the pointers.
struct ImageLayout {
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride_bytes = 0;
  PixelFormat format = PixelFormat::kYuyv;
  std::ptrdiff_t chroma_offset = 0;  // NV12: chroma plane - data, in bytes
  std::ptrdiff_t chroma_stride_bytes = 0;

  static ImageLayout of(const ImageView& image);
  bool operator==(const ImageLayout& o) const;
};

// One pixel of a scan line: (u, v) and the byte offset the classifier loads:
// the 4-byte pixel pair for YUYV/UYVY (parity = u & 1), the Y sample otherwise.
struct ScanPixel {
  std::uint32_t offset = 0;
  std::uint16_t u = 0;
  std::uint16_t v = 0;
};

struct ScanRay {
  double angle_rad = 0.0;
  double cos = 1.0;
  double sin = 0.0;
  bool in_view = false;
  // Range (m) of the near and far ends of the scanned part: the exact ends of
  // the visible interval (with a body mask: of the first and last pixel).
  double near_m = 0.0;
  double far_m = 0.0;
  // Pinhole cameras: the exact image segment of the visible part, near → far
  // (the pixels are its rounding); used to place boundaries with sub-pixel care.
  double u_near = 0.0, v_near = 0.0, u_far = 0.0, v_far = 0.0;
  // And the robot-frame direction through its point near + t (far - near),
  // dir_near + t dir_step: K⁻¹ is linear, so a ground range along the segment
  // needs no call into the camera (`has_dirs` false: the camera is asked).
  Eigen::Vector3d dir_near = Eigen::Vector3d::Zero(), dir_step = Eigen::Vector3d::Zero();
  bool has_dirs = false;
  std::uint32_t first_pixel = 0;
  std::uint32_t num_pixels = 0;
  // One image step across the line (1, 0) or (0, 1): where smoothing looks.
  std::int8_t across_u = 1, across_v = 0;
  // Every pixel's ScanOptions::smooth_px neighbours either side across the
  // line lie in the image: smoothing needs no clamp on this ray.
  bool across_inside = false;
};

// Pixels of the image that belong to the robot's body (from ScanOptions::body_mask).
class BodyMask {
 public:
  BodyMask() = default;
  BodyMask(const std::vector<std::array<double, 2>>& polygon, int width, int height);
  bool empty() const { return inside_.empty(); }
  bool contains(int u, int v) const {
    return !inside_.empty() && inside_[static_cast<std::size_t>(v) * width_ + u] != 0;
  }

 private:
  int width_ = 0;
  std::vector<std::uint8_t> inside_;
};

class ScanGeometry {
 public:
  // Reserves for `num_angles` rays in a width x height image, so that compute()
  // never allocates afterwards (but once for a new angle increment).
  void reserve(int num_angles, int width, int height);

  const std::vector<ScanRay>& rays() const { return rays_; }
  const ScanPixel* pixels(const ScanRay& ray) const { return pixels_.data() + ray.first_pixel; }
  const ScanPixel* allPixels() const { return pixels_.data(); }
  std::size_t numPixels() const { return used_; }
  std::size_t pixelCapacity() const { return capacity_; }
  const ImageLayout& layout() const { return layout_; }
  const PlacedCamera& camera() const { return camera_; }

  // Range (m along the ray) of the boundary before pixel i of `ray`: the
  // midpoint of pixels i-1 and i (sub-pixel near edge); near_m for i = 0.
  double rangeBefore(const ScanRay& ray, std::uint32_t i) const;
  // Range of the centre of pixel i.
  double rangeAt(const ScanRay& ray, std::uint32_t i) const;

  // Number of rays in view.
  int raysInView() const;
  // ScanOptions::smooth_px of the options it was computed with.
  int smoothPx() const { return smooth_px_; }

 private:
  friend Status computeScanGeometry(const PlacedCamera&, const ScanOptions&, const ImageLayout&,
                                    const BodyMask&, ScanGeometry&, const std::uint8_t*);
  double groundRange(const ScanRay& ray, double u, double v) const;

  std::vector<ScanRay> rays_;
  std::vector<ScanPixel> pixels_;  // sized to capacity_; the first used_ hold pixels
  std::size_t used_ = 0;
  std::vector<double> cos_, sin_;  // per ray, for increment_deg_
  double increment_deg_ = 0.0;
  int smooth_px_ = 0;
  std::size_t capacity_ = 0;
  ImageLayout layout_;
  PlacedCamera camera_;
};

// Fills `out` for the camera at its pose. Fails when the layout does not match
// the camera's image size or the options are invalid; a pose whose view holds
// no floor gives rays that are all out of view (not an error). With `prefetch`
// (the frame about to be scanned), every scan pixel's cache line is requested
// as soon as its address is known, so memory latency hides behind the geometry.
Status computeScanGeometry(const PlacedCamera& camera, const ScanOptions& options,
                           const ImageLayout& layout, const BodyMask& mask, ScanGeometry& out,
                           const std::uint8_t* prefetch = nullptr);

// A run of pixels of one class along a scan line (pixel indices first ..
// first + count - 1 of the ray), with the image coordinates of its ends.
struct Run {
  std::uint8_t class_id = 0;
  std::uint16_t first = 0;
  std::uint16_t count = 0;
  std::uint16_t u0 = 0, v0 = 0;  // first pixel
  std::uint16_t u1 = 0, v1 = 0;  // last pixel
};

class ScanRuns {
 public:
  void reserve(const ScanGeometry& geometry);
  const Run* runs(int ray) const { return runs_.data() + first_[ray]; }
  std::uint32_t numRuns(int ray) const { return count_[ray]; }
  int numRays() const { return static_cast<int>(count_.size()); }
  // The luminance (Y; with smoothing, its mean across the line) of each pixel
  // of `ray`, when classifyScanLines was asked to keep it; else nullptr.
  const std::uint8_t* luma(const ScanRay& ray) const {
    return has_luma_ ? luma_.data() + ray.first_pixel : nullptr;
  }
  // The colour-table box (ColorTable::index) each pixel of `ray` was looked up
  // in, when classifyScanLines was asked to keep it; else nullptr.
  const std::uint16_t* boxes(const ScanRay& ray) const {
    return has_boxes_ ? boxes_.data() + ray.first_pixel : nullptr;
  }
  bool hasBoxes() const { return has_boxes_; }

 private:
  friend Status classifyScanLines(const ScanGeometry&, const ColorTable&, const ImageView&,
                                  ScanRuns&, bool, bool, bool);
  friend Status runLengthEncodeLabels(const ScanGeometry&, const std::uint8_t*, std::ptrdiff_t,
                                      ScanRuns&);
  // Empties the runs and sizes the per-ray index for `geometry` (allocates only
  // before warm-up).
  void prepare(const ScanGeometry& geometry, bool keep_luma, bool keep_boxes);
  std::vector<std::uint8_t> luma_;  // per scan pixel, when has_luma_
  bool has_luma_ = false;
  std::vector<std::uint16_t> boxes_;  // per scan pixel, when has_boxes_
  bool has_boxes_ = false;
  std::vector<Run> runs_;
  std::vector<std::uint32_t> first_;
  std::vector<std::uint32_t> count_;
};

// Classifies the pixels of every scan line (one table lookup each, of the
// pixel's colour or, with ScanOptions::smooth_px, of its mean across the line)
// and run-length encodes them. The image must have the geometry's layout.
// `prefetch` issues software prefetches a few pixels ahead (the addresses are
// known in advance); false gives the plain loop (bench: pipeline_noprefetch).
// `keep_luma` also keeps each scan pixel's luminance (ScanRuns::luma; for
// ObjectOptions::darker_type); `keep_boxes` each one's colour-table box
// (ScanRuns::boxes; for ObjectOptions::near_ground_learn).
Status classifyScanLines(const ScanGeometry& geometry, const ColorTable& table,
                         const ImageView& image, ScanRuns& out, bool prefetch = true,
                         bool keep_luma = false, bool keep_boxes = false);

// The class of any pixel of a frame, for rules that look beside a scan line
// (ObjectRule::min_across_m): the colour table's (with the geometry's
// smoothing across `across_u`, `across_v`), or a segmented image's. Holds
// pointers into the frame and the table, which must outlive it; a default one
// knows no pixel (classOf returns 0 — tests only).
class PixelClasses {
 public:
  PixelClasses() = default;
  PixelClasses(const ScanGeometry& geometry, const ColorTable& table, const ImageView& image);
  PixelClasses(const ScanGeometry& geometry, const std::uint8_t* labels,
               std::ptrdiff_t labels_stride)
      : labels_(labels), labels_stride_(labels_stride) {
    layout_.width = geometry.layout().width;
    layout_.height = geometry.layout().height;
  }

  bool known() const { return lut_ != nullptr || labels_ != nullptr; }
  int width() const { return layout_.width; }
  int height() const { return layout_.height; }
  // (u, v) must lie in the image.
  std::uint8_t classOf(int u, int v, int across_u, int across_v) const;
  // ... and its (smoothed) luminance in `luma` and colour-table box in `box`
  // (left as they are for labels).
  std::uint8_t classOf(int u, int v, int across_u, int across_v, std::uint8_t& luma,
                       std::uint16_t& box) const;

 private:
  std::uint16_t meanBox(int u, int v, int across_u, int across_v, std::uint8_t& luma) const;
  const std::uint8_t* data_ = nullptr;  // the frame's first byte (ImageView::data)
  ImageLayout layout_;
  std::uint16_t (*mean_box_)(const std::uint8_t*, const ImageLayout&, int, int, int, int, int,
                             std::uint8_t&) = nullptr;
  const std::uint8_t* lut_ = nullptr;
  int smooth_px_ = 0;
  const std::uint8_t* labels_ = nullptr;
  std::ptrdiff_t labels_stride_ = 0;
};

// The same runs from an image that is already segmented (one class id per
// pixel, row r at labels + r * labels_stride), as when another module does the
// segmentation (the paper's setting); also the "full_classify_scan" baseline.
Status runLengthEncodeLabels(const ScanGeometry& geometry, const std::uint8_t* labels,
                             std::ptrdiff_t labels_stride, ScanRuns& out);

}  // namespace vsonar
