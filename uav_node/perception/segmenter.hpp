// Water / obstacle segmentation of the downward camera, behind one interface:
//  - NetworkSegmenter: the trained DeepLab-style network (models/segmenter.onnx,
//    tools/train_segmenter.sh) run by OpenCV's dnn module;
//  - ClassicalSegmenter: the baseline, a two-class Gaussian (quadratic
//    discriminant) model on colour (CIE Lab) and texture (local contrast),
//    fitted to the same training images; also the fallback when no network
//    model file is present.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

namespace tandem::core {
class ConfigReader;
}

namespace tandem::uav {

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // The obstacle mask of an RGB image (CV_8UC3): CV_8UC1, 1 obstacle, 0
  // water, at the segmenter's working size (working_size(); the caller maps
  // pixels back with core::scaled intrinsics).
  virtual cv::Mat segment(const cv::Mat& rgb) = 0;
  virtual cv::Size working_size(const cv::Size& image) const = 0;
  virtual std::string name() const = 0;
};

struct SegmenterConfig {
  // "network", "classical", or "auto": the network when its model file
  // exists, else the classical baseline.
  std::string kind = "auto";
  std::string model_config;      // the network's segmenter.yaml (model file and input size)
  std::string classical_config;  // the classical model's parameters; empty: built-in defaults
  int threads = 2;               // OpenCV's worker threads
};

// Builds the segmenter the config asks for; `note` (if non-null) says which
// and why (e.g. "no network model at ...: classical baseline"). Throws
// std::runtime_error when the asked-for kind cannot be built.
std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config, std::string* note = nullptr);

// The network: reads model_config (written by tools/train_segmenter.py) for
// the model file (relative to the yaml) and the fixed input size; the
// normalisation is inside the graph, so the input is RGB in 0..255.
class NetworkSegmenter : public Segmenter {
 public:
  explicit NetworkSegmenter(const std::string& model_config);
  cv::Mat segment(const cv::Mat& rgb) override;
  cv::Size working_size(const cv::Size&) const override { return input_size_; }
  std::string name() const override { return "network"; }

 private:
  cv::dnn::Net net_;
  cv::Size input_size_;
  cv::Mat resized_;
  cv::Mat blob_;
};

// Per-class Gaussian over features f = (L, a, b, local contrast of L): the
// pixel is an obstacle when log N(f; obstacle) + log prior(obstacle) exceeds
// the same for water. Works at `scale` of the image's size; a 3 x 3 opening
// removes isolated pixels (sun glints).
struct ClassicalModel {
  double scale = 0.5;
  int contrast_window_px = 5;
  double mean[2][4] = {};  // [class][feature]
  double inverse_covariance[2][4][4] = {};
  double log_normaliser[2] = {};  // -0.5 log det(cov) + log prior
};

// The built-in parameters: models/classical_segmenter.yaml (fitted by
// tools/fit_classical_segmenter to the shipped training set), embedded at
// build time.
ClassicalModel default_classical_model();
ClassicalModel load_classical_model(const std::string& path);
// The same from an open reader (calls finish()).
ClassicalModel read_classical_model(core::ConfigReader& reader);
void save_classical_model(const ClassicalModel& model, const std::string& path);
// Features of one RGB image at the model's scale (CV_32FC4).
cv::Mat classical_features(const ClassicalModel& model, const cv::Mat& rgb);
// Fits the Gaussians to labelled images (label 1 obstacle, 0 water, at the
// images' size).
ClassicalModel fit_classical_model(const std::vector<cv::Mat>& rgbs, const std::vector<cv::Mat>& labels,
                                   double scale = 0.5, int contrast_window_px = 5);

class ClassicalSegmenter : public Segmenter {
 public:
  explicit ClassicalSegmenter(ClassicalModel model = default_classical_model()) : model_(model) {}
  cv::Mat segment(const cv::Mat& rgb) override;
  cv::Size working_size(const cv::Size& image) const override;
  std::string name() const override { return "classical"; }

 private:
  ClassicalModel model_;
};

}  // namespace tandem::uav
