// Rendering a Scene as a camera sees it (issue 12): one ray per pixel through
// the camera model, then what real light and real cameras add, each of which
// can be switched off (RenderOptions; RenderOptions::plain() is the first
// simulator's flat renderer):
//
//   scene ─► ray cast ─► light: area lights, soft shadows on the floor, shading
//   by orientation, floor texture ─► anti-aliased edges ─► optics: blur,
//   vignetting ─► camera: exposure, white balance, gamma ─► sensor noise ─► RGB
//
// Light is linear; surfaces' rgb is their colour under white light of
// intensity 1, in display (gamma-encoded) units. Depends on the core library only.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/result.hpp"
#include "vsonar/sim/scene.hpp"

namespace vsonar::sim {

// Linear RGB (luminance 1) of the light of a black body at `kelvin`, as a camera
// white-balanced for daylight (6500 K → (1, 1, 1)) records it: 3000 K is orange,
// 9000 K blue. Valid for 1500..15000 K (clamped).
Eigen::Vector3d lightColour(double kelvin);

struct RenderOptions {
  // Soft shadows cast on the floor by every object, from each area light
  // sampled at `shadow_samples` points (1..32). Off: lights shade, nothing
  // casts a shadow. Objects do not shadow each other (only the floor).
  bool shadows = true;
  int shadow_samples = 16;
  // The scene's floor texture and patches (Scene::floor_texture).
  bool floor_texture = true;
  // Pixels whose neighbours see another surface are the mean of 4 rays.
  bool antialias = true;
  // Optics: each pixel mixes in this share of its 3x3 binomial neighbourhood.
  double blur = 0.35;
  // The image corners get (1 − vignetting) of the centre's light (quadratic in
  // the distance from the centre).
  double vignetting = 0.25;
  // The camera's encoding of linear light: value = 255 · light^(1/gamma). 1:
  // linear, as the plain renderer.
  double gamma = 2.2;
  // The camera's exposure (a linear gain) and white balance (gains per channel);
  // CameraResponse sets them frame by frame for an automatic camera.
  double exposure = 1.0;
  Eigen::Vector3d white_balance{1, 1, 1};
  // Sensor noise per channel (0..255 units): read noise, and shot noise whose
  // variance grows with the signal: sigma² = noise_sigma² + shot_noise · value.
  double noise_sigma = 2.0;
  double shot_noise = 0.5;
  unsigned seed = 1;
  // Shading of scenes without area lights (the plain model):
  // ambient + diffuse · max(0, n · (−light_dir)), times the lamp's fall-off.
  double ambient = 0.55;
  double diffuse = 0.45;

  // The first simulator's renderer: no shadows, texture, anti-aliasing, blur or
  // vignetting, linear colours, read noise only.
  static RenderOptions plain();
  Status validate() const;
};

// The frame's light before exposure and white balance, what an automatic
// camera measures to set them.
struct RenderStats {
  double mean_luminance = 0.0;        // linear, Rec. 709 weights
  Eigen::Vector3d mean_rgb{0, 0, 0};  // linear
};

// The light that reaches a scene's floor, found once per scene: per cell (1 cm,
// coarser for floors over ~60 m²) the irradiance of the ambient light and of
// every area light, with soft shadows from every object except the `dynamic`
// boxes (walking robots: the renderer shadows those per frame), times the floor
// texture. Stored without Lighting::brightness, which may change frame by frame
// (a light that dims). Cells are bilinearly interpolated; outside the map (an
// endless floor far away) the floor is lit without shadows or texture.
class FloorLighting {
 public:
  FloorLighting() = default;
  static FloorLighting build(const Scene& scene, const RenderOptions& options,
                             const std::vector<int>& dynamic_boxes = {});

  bool empty() const { return nx_ == 0; }
  double cellSize() const { return cell_m_; }
  int cells() const { return nx_ * ny_; }
  const std::vector<int>& dynamicBoxes() const { return dynamic_; }
  bool shadows() const { return shadows_; }
  // For the per-frame shadows of dynamic boxes: the floor texture's factor and
  // light `light`'s share that static objects let through at p (nearest cell);
  // false when not kept (no dynamic boxes) or outside.
  bool staticShare(const Eigen::Vector2d& p, int light, float& texture, float& visible) const;
  // The stored irradiance (without brightness) at floor point p, if inside.
  bool lookup(const Eigen::Vector2d& p, Eigen::Vector3f& out) const {
    const float x = static_cast<float>((p.x() - origin_.x()) * inv_cell_);
    const float y = static_cast<float>((p.y() - origin_.y()) * inv_cell_);
    if (!(x >= 0.0f && y >= 0.0f && x < static_cast<float>(nx_ - 1) &&
          y < static_cast<float>(ny_ - 1)))
      return false;
    const int i = static_cast<int>(x), j = static_cast<int>(y);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j);
    const std::uint16_t* a = rgb_.data() + 3 * (static_cast<std::size_t>(j) * nx_ + i);
    const std::uint16_t* b = a + 3 * static_cast<std::size_t>(nx_);
    const float w00 = (1 - fx) * (1 - fy) * unit_, w10 = fx * (1 - fy) * unit_;
    const float w01 = (1 - fx) * fy * unit_, w11 = fx * fy * unit_;
    out = {w00 * a[0] + w10 * a[3] + w01 * b[0] + w11 * b[3],
           w00 * a[1] + w10 * a[4] + w01 * b[1] + w11 * b[4],
           w00 * a[2] + w10 * a[5] + w01 * b[2] + w11 * b[5]};
    return true;
  }

 private:
  // Irradiance in units of 1/16384 (up to 4; coarser for brighter floors): 6
  // bytes a cell, so that an arena's map (~150,000 cells) stays in the cache.
  float unit_ = 1.0f / 16384.0f;
  Eigen::Vector2d origin_{0, 0};  // centre of cell (0, 0)
  double cell_m_ = 0.01, inv_cell_ = 100.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint16_t> rgb_;        // 3 per cell, row-major
  std::vector<std::uint8_t> visibility_;  // per light, per cell (with dynamic boxes only)
  std::vector<float> texture_;            // per cell (with dynamic boxes only)
  std::vector<int> dynamic_;
  bool shadows_ = false;
};

// Renders frames of one camera model: each pixel's ray (through the model's
// distortion, so frames are distorted as the model says) is found once.
class Renderer {
 public:
  explicit Renderer(const CameraModel& model);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // RGB (r, g, b bytes per pixel, rows without padding) and, if `labels` is not
  // null, the colour class of every pixel's centre (an index into
  // `class_names`, 255 when the surface's class is not among them). `camera`
  // must use a model of this size. The floor's light comes from `lighting`
  // (built for this scene with these options); without it, it is built for
  // this frame alone when the scene needs one (area lights or a floor texture).
  // `stats` meters the frame on a grid of every 8th pixel, as a camera's
  // automatic exposure does. With `only` (a flag per pixel), only those pixels
  // are rendered (as the full frame would have them, noise included: it is
  // per pixel); the rest of `rgb` is left as it was (labels: 255) — the closed
  // loop renders just what the vision pipeline reads.
  void render(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
              std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels = nullptr,
              const std::vector<std::string>& class_names = {},
              const FloorLighting* lighting = nullptr, RenderStats* stats = nullptr,
              const std::vector<std::uint8_t>* only = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One frame with a Renderer made for it.
void renderRgb(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
               std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels = nullptr,
               const std::vector<std::string>& class_names = {});

// An automatic camera: exposure and white balance follow the light with a lag,
// as a real camera's do after the light changes (a lamp switched, a cloud).
struct CameraResponseOptions {
  bool auto_exposure = true;
  bool auto_white_balance = true;
  double target_luminance = 0.18;  // linear mean the exposure aims at (mid grey)
  double exposure_time_constant_s = 0.8;
  double white_balance_time_constant_s = 2.5;
  double min_exposure = 0.2, max_exposure = 5.0;
  Status validate() const;
};

class CameraResponse {
 public:
  explicit CameraResponse(const CameraResponseOptions& options = {});
  // The current exposure and white balance into `o` (unchanged where not automatic).
  void apply(RenderOptions& o) const;
  // After a frame: moves toward what the frame asks for, by 1 − exp(−dt/τ); the
  // first update converges at once (the camera ran before the robot started).
  void update(const RenderStats& stats, double dt_s);
  double exposure() const { return exposure_; }
  const Eigen::Vector3d& whiteBalance() const { return white_balance_; }

 private:
  CameraResponseOptions options_;
  double exposure_ = 1.0;
  Eigen::Vector3d white_balance_{1, 1, 1};
  bool converged_ = false;
};

// The automatic camera settled on one view: a probe frame rendered with
// `probe` (its exposure and white balance as they were) and metered, converged
// at once.
CameraResponse settledCamera(Renderer& renderer, const Scene& scene, const PlacedCamera& camera,
                             const RenderOptions& probe, const FloorLighting* lighting,
                             const CameraResponseOptions& options = {});

// A light level that changes during a run: every min..max_interval_s the
// brightness steps to a new factor in [min_factor, max_factor] of the scene's,
// over transition_s (smoothly).
struct LightChangeOptions {
  bool enabled = true;
  double min_interval_s = 8.0, max_interval_s = 20.0;
  double min_factor = 0.6, max_factor = 1.4;
  double transition_s = 1.0;
  Status validate() const;
};

class LightSchedule {
 public:
  LightSchedule() = default;
  LightSchedule(const LightChangeOptions& options, unsigned seed, double seconds);
  // The factor at time t (1 when disabled).
  double factor(double t_s) const;

 private:
  struct Change {
    double t_s, from, to;
  };
  std::vector<Change> changes_;
  double transition_s_ = 1.0;
};

// RGB → YUYV with vsonar::rgbToYuv (chroma averaged over each pixel pair).
std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height);
void rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height,
               std::vector<std::uint8_t>& out);

}  // namespace vsonar::sim
