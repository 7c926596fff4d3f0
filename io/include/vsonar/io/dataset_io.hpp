// The files of `vsonar dataset` and `vsonar eval` (SPEC §4, docs/dataset.md):
// per scene NAME.png (the camera image), NAME_labels.png (classes painted in
// their display_rgb) and NAME.json (the camera and the exact truth per ground
// ray); eval.json (the scores) and the pictures of the worst scenes.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/evaluation.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io {

inline constexpr const char* kDatasetSceneFormat = "vsonar-dataset-scene";
inline constexpr const char* kEvalFormat = "vsonar-eval";

struct DatasetScene {
  std::string name;
  std::string image;  // file names in the scene's folder
  std::string labels;
  unsigned seed = 0;
  CameraInfo camera_info;
  std::array<double, 3> xyz{0, 0, 0};  // camera.pose: robot_T_camera (URDF)
  std::array<double, 3> rpy{0, 0, 0};
  std::vector<ColorClass> classes;  // names and display_rgb of the labels
  double angle_increment_rad = 0.0;
  SceneTruth truth;  // one entry per angle of the scan, in view or not
  // How the scene was made (brightness, lights, exposure, ...): name → numbers.
  std::vector<std::pair<std::string, std::vector<double>>> conditions;
};

std::string datasetSceneJson(const DatasetScene& scene);
// `origin` names the file in messages ("scene_0003.json: rays[4].objects.wall.range_m: ...").
Result<DatasetScene> parseDatasetScene(const std::string& json, const std::string& origin);

// Whether the text is a dataset scene's JSON, or what `vsonar eval` wrote
// (their "format" key says so).
bool looksLikeDatasetScene(const std::string& json);
bool looksLikeEvalResult(const std::string& json);

// Checks that the dataset's classes are the config's (the same names and
// display colours, in the same order).
Status checkSameClasses(const std::vector<ColorClass>& dataset, const ColorOptions& config,
                        const std::string& origin);

// Everything `vsonar eval` writes in eval.json: the keys of SPEC §4 and each
// scene's score. `meta` holds what was scored with what (config, table, folder),
// match_tolerance the relative range tolerance the scores were made with.
std::string evalJson(const EvalSummary& summary, const std::vector<SceneScore>& scenes,
                     const std::vector<std::pair<std::string, std::string>>& meta,
                     double match_tolerance, int worst = 10);

// The summary as a table for a terminal.
std::string evalTable(const EvalSummary& summary, const std::vector<SceneScore>& scenes,
                      int worst = 5);

// One scene's picture for `vsonar eval --overlay`: the Figure-1 overlay with
// what was missed (crosses) and what was reported where nothing is (rings),
// beside the segmentation and the truth (its label image, or the camera image,
// with every true object marked in its kind's colour), under a caption.
RgbImage drawEvalPanels(const RgbImage& figure1, const RgbImage& segmentation,
                        const RgbImage& truth_image, int scale, const ScanGeometry& geometry,
                        const SceneTruth& truth, const SceneScore& score);

// The colour a kind is drawn in (truth panels, legends).
std::array<std::uint8_t, 3> truthKindColour(TruthKind kind);

}  // namespace vsonar::io
